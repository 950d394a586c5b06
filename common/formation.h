// Task-formation shapes: the desired offsets delta*_i of each robot from the formation centre,
// expressed in the frame where the reference direction u_ref is +x.
#pragma once

#include <vector>

#include "common/geometry.h"

namespace erc {

// Regular polygon: (R cos(2 pi i/n), R sin(2 pi i/n), 0) for i = 0..n-1. n <= 0 gives none.
std::vector<Vec3> polygon_offsets(int n, double radius_m);

// V pointing along +x: the tip (1, 0, 0) * spacing first, then the arm points
// (1 - k, +-0.5 k, 0) * spacing for k = 1..m ordered by y descending. With even n the left
// (+y) arm has the extra point. n <= 0 gives none.
std::vector<Vec3> vshape_offsets(int n, double spacing_m);

// Column behind the leader: (-i * spacing, 0, 0) for i = 0..n-1. n <= 0 gives none.
std::vector<Vec3> line_offsets(int n, double spacing_m);

// Extent of the offsets across the direction of travel: max minus min of their components along
// the unit left-perpendicular of u_ref in the xy plane. 0 for no offsets, or when u_ref has no
// x or y component.
double formation_width(const std::vector<Vec3>& offsets, const Vec3& u_ref);

// Extent of the offsets along the direction of travel: max minus min of their components along
// u_ref made unit. 0 for no offsets, or no u_ref.
double formation_depth(const std::vector<Vec3>& offsets, const Vec3& u_ref);

// The smallest distance between two offsets; 0 for fewer than two.
double formation_spacing(const std::vector<Vec3>& offsets);

}  // namespace erc
