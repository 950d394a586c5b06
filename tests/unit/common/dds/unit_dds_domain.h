// The DDS domains of the unit tests that run real participants: each test on a domain of its own,
// away from the integration tests' 40-99, from ERC_UNIT_DDS_DOMAIN (default 200) on.
// Offsets: the fault transport's tests 0-2, the start gate's 20.
#pragma once

#include <cstdlib>
#include <string>

namespace erc::dds {

inline int unit_dds_domain(int offset) {
  const char* base = std::getenv("ERC_UNIT_DDS_DOMAIN");
  return (base ? std::atoi(base) : 200) + offset;
}

// The shipped loopback-only profiles, from the source tree (the tests do not run from bin/).
inline std::string unit_dds_profiles() { return std::string(ERC_SOURCE_DIR) + "/deploy/dds/erc_profiles.xml"; }

}  // namespace erc::dds
