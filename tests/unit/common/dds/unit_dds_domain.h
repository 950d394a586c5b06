// The DDS domains of the unit tests that run real participants: each test on a domain of its own,
// away from the integration tests' 40-99, from ERC_UNIT_DDS_DOMAIN (default 200) on.
// Offsets: the fault transport's tests 0-2, the start gate's 20.
#pragma once

#include <cstdlib>

namespace erc::dds {

inline int unit_dds_domain(int offset) {
  const char* base = std::getenv("ERC_UNIT_DDS_DOMAIN");
  return (base ? std::atoi(base) : 200) + offset;
}

}  // namespace erc::dds
