// The text of idl/erc_msgs.idl, built into the program (idl/idl_text.cmake), for recordings that
// carry the schema of the messages they hold.
#pragma once

#include <string_view>

namespace erc::msg {
std::string_view idl_text();
}  // namespace erc::msg
