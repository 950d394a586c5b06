# Writes OUT, a C++ source whose erc::msg::idl_text() returns the text of IDL as it is.
file(READ ${IDL} text)
# A raw string literal whose delimiter the IDL does not hold.
if(text MATCHES "\\)erc_idl\"")
  message(FATAL_ERROR "${IDL} holds the raw string delimiter )erc_idl\"")
endif()
file(WRITE ${OUT} "// Generated from ${IDL} at build time.\n#include <string_view>\nnamespace erc::msg {\nstd::string_view idl_text() { return R\"erc_idl(${text})erc_idl\"; }\n}  // namespace erc::msg\n")
