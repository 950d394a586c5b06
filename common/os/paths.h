// Where the project's programs and data are, found from the running program's own place: the
// programs sit together in PREFIX/bin and the data in PREFIX/share/erc, in an installed prefix
// and in the build tree alike (build/bin, build/share/erc). Nothing depends on where the
// sources were.
#pragma once

#include <string>
#include <string_view>

namespace erc {

// The program `name` (e.g. "erc-world"): in $ERC_BIN_DIR when set (another build's), else
// next to the running program.
std::string program_path(std::string_view name);

// A file or folder of the project's data (e.g. "dds/erc_profiles.xml", "presets.yaml",
// "scenarios"): PREFIX/share/erc/`relative`, PREFIX being the running program's folder's parent.
std::string data_path(std::string_view relative);

// The Fast DDS profiles a participant loads unless told otherwise: $ERC_DDS_PROFILES when set,
// else the shipped loopback-only profiles, data_path("dds/erc_profiles.xml").
std::string default_dds_profiles();

}  // namespace erc
