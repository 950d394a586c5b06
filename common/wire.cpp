#include "common/wire.h"

#include <cmath>

#include "common/dds_node.h"

namespace erc::dds {

Mode mode_from_wire(std::uint8_t code) {
  switch (code) {
    case erc::msg::MODE_FORMATION: return Mode::kFormation;
    case erc::msg::MODE_TAILGATING: return Mode::kTailgating;
    default: return Mode::kNone;
  }
}

erc::msg::MsgHeader HeaderStamper::next(std::int64_t step) {
  erc::msg::MsgHeader h;
  h.incarnation(incarnation_);
  h.seq(++seq_);
  h.step(static_cast<std::uint32_t>(step));
  h.stamp_ns(wall_clock_ns());
  return h;
}

bool all_finite(const erc::msg::Vector3& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}

}  // namespace erc::dds
