// Conversions between the wire types (idl/) and the cores' value types, and message checks.
#pragma once

#include <cstdint>

#include "common/geometry.h"
#include "common/run_record.h"
#include "idl/erc_msgs.h"

namespace erc::dds {

inline Vec3 from_wire(const erc::msg::Vector3& v) { return Vec3(v.x(), v.y(), v.z()); }
inline erc::msg::Vector3 to_wire(const Vec3& v) {
  erc::msg::Vector3 out;
  out.x(v.x());
  out.y(v.y());
  out.z(v.z());
  return out;
}
Mode mode_from_wire(std::uint8_t code);
inline std::uint8_t mode_to_wire(Mode mode) { return static_cast<std::uint8_t>(mode); }

// Stamps a header: the writer's incarnation, its next seq, the step, the wall clock.
class HeaderStamper {
 public:
  explicit HeaderStamper(std::uint64_t incarnation) : incarnation_(incarnation) {}
  erc::msg::MsgHeader next(std::int64_t step);
  std::uint64_t incarnation() const { return incarnation_; }

 private:
  std::uint64_t incarnation_;
  std::uint64_t seq_ = 0;
};

bool all_finite(const erc::msg::Vector3& v);

}  // namespace erc::dds
