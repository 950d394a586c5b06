#include "common/formation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace erc {

std::vector<Vec3> polygon_offsets(int n, double radius_m) {
  std::vector<Vec3> out;
  if (n <= 0) return out;
  out.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    // (2 pi / n) i, in the published implementation's order: its figures depend on the bits.
    const double a = 2.0 * std::numbers::pi / static_cast<double>(n) * static_cast<double>(i);
    out.emplace_back(radius_m * std::cos(a), radius_m * std::sin(a), 0.0);
  }
  return out;
}

std::vector<Vec3> vshape_offsets(int n, double spacing_m) {
  std::vector<Vec3> out;
  if (n <= 0) return out;
  out.reserve(static_cast<std::size_t>(n));
  out.emplace_back(spacing_m, 0.0, 0.0);
  const int arm_points = n - 1;
  const int left = (arm_points + 1) / 2;  // the extra point of an even n goes left
  const int right = arm_points / 2;
  // Left arm from its far end (largest y) in towards the tip, then the right arm outwards.
  for (int k = left; k >= 1; --k) {
    out.emplace_back((1.0 - k) * spacing_m, 0.5 * k * spacing_m, 0.0);
  }
  for (int k = 1; k <= right; ++k) {
    out.emplace_back((1.0 - k) * spacing_m, -0.5 * k * spacing_m, 0.0);
  }
  return out;
}

std::vector<Vec3> line_offsets(int n, double spacing_m) {
  std::vector<Vec3> out;
  if (n <= 0) return out;
  out.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) out.emplace_back(-static_cast<double>(i) * spacing_m, 0.0, 0.0);
  return out;
}

namespace {
// Max minus min of the offsets' components along `direction` (made unit); 0 for no offsets or
// no direction.
double extent_along(const std::vector<Vec3>& offsets, const Vec3& direction) {
  const double norm = direction.norm();
  if (offsets.empty() || norm == 0.0) return 0.0;
  const Vec3 unit = direction / norm;
  double lo = unit.dot(offsets.front());
  double hi = lo;
  for (const Vec3& o : offsets) {
    const double c = unit.dot(o);
    lo = std::min(lo, c);
    hi = std::max(hi, c);
  }
  return hi - lo;
}
}  // namespace

double formation_width(const std::vector<Vec3>& offsets, const Vec3& u_ref) {
  return extent_along(offsets, left_of(u_ref));
}

double formation_depth(const std::vector<Vec3>& offsets, const Vec3& u_ref) { return extent_along(offsets, u_ref); }

double formation_spacing(const std::vector<Vec3>& offsets) {
  if (offsets.size() < 2) return 0.0;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < offsets.size(); ++i) {
    for (std::size_t j = i + 1; j < offsets.size(); ++j) best = std::min(best, (offsets[i] - offsets[j]).norm());
  }
  return best;
}

}  // namespace erc
