// The world's obstacle scene: nearest points of the map's obstacles to a robot, over FCL.
//
// Every obstacle is built as an FCL shape (polygon prism -> fcl::Convexd, box -> fcl::Boxd,
// cylinder -> fcl::Cylinderd, sphere -> fcl::Sphered) and registered in an
// fcl::DynamicAABBTreeCollisionManagerd, which culls the obstacles out of range.
//
// Exactness. The controller's results must reproduce published figures, and the reference
// computes the nearest point of a polygon analytically. FCL 0.7's GJK on fcl::Convexd is not
// reliable for that (measured on the paper's map, query = zero-radius fcl::Sphere): GST_LIBCCD
// is exact to ~2e-14 except within ~1e-9 m of a prism's mid-height plane, where it returns a top
// or bottom vertex instead of the point on the vertical edge or face (errors up to 2 m, whatever
// the tolerance), and by up to 2 m 100 m away at the default distance_tolerance 1e-6 (fine at
// 1e-9); GST_INDEP is off by up
// to ~0.75 m on a few queries in ten thousand, whatever the tolerance. So polygon prisms are
// answered in closed form here: clamp z to [z_min, z_max]; if (x, y) is inside the polygon the
// answer is the point itself at the clamped z, otherwise it is the 2D nearest point of the
// polygon boundary (for each edge the perpendicular foot when it falls on the edge, else the
// nearer endpoint; the closest over the edges) at the clamped z. Boxes, cylinders and spheres go
// through fcl::distance, whose sphere-vs-primitive routines are closed-form (exact to ~1e-16,
// either solver). FCL's tree does the range culling for all kinds. fcl_nearest_point() gives
// FCL's own GJK answer, for checks and measurements.
//
// Inside. A query point inside an obstacle or on its surface gets the point itself as the
// nearest point and distance 0 (never a negative distance): distance_m is always
// |point - p| >= 0, and clearance() is 0 for a point inside an obstacle.
//
// const member functions may be called concurrently from several threads.
#pragma once

#include <memory>
#include <vector>

#include "common/geometry.h"
#include "common/scenario.h"

namespace erc::world {

struct ObstaclePoint {
  int obstacle = -1;          // index into the obstacle list the scene was built from
  Vec3 point = Vec3::Zero();  // nearest point of that obstacle to the query point
  double distance_m = 0;      // |point - query point|; 0 when the query point is inside
};

// FCL's narrowphase solvers, for fcl_nearest_point().
enum class GjkSolver { kLibccd, kIndep };

class ObstacleScene {
 public:
  // Throws std::invalid_argument for an obstacle that cannot be built: a polygon with fewer
  // than 3 distinct vertices, not convex, of zero area, or with z_min_m >= z_max_m; a box with
  // a non-positive size, a cylinder or sphere with a non-positive radius or height; any
  // non-finite number. Polygons may be given clockwise or counter-clockwise.
  explicit ObstacleScene(const std::vector<Obstacle>& obstacles);
  ~ObstacleScene();
  ObstacleScene(ObstacleScene&&) noexcept;
  ObstacleScene& operator=(ObstacleScene&&) noexcept;
  ObstacleScene(const ObstacleScene&) = delete;
  ObstacleScene& operator=(const ObstacleScene&) = delete;

  // Nearest point of every obstacle whose distance from p is <= range_m, sorted by obstacle
  // index. range_m = +infinity: every obstacle. range_m negative or NaN: none.
  std::vector<ObstaclePoint> nearest_points(const Vec3& p, double range_m) const;

  // Smallest distance from p to any obstacle: +infinity when there is none, 0 when p is inside
  // one. *nearest_obstacle (when given) gets that obstacle's index, the lowest index on a tie,
  // or -1 when there is no obstacle.
  double clearance(const Vec3& p, int* nearest_obstacle = nullptr) const;

  // The nearest point of one obstacle (same conventions as nearest_points, no range).
  ObstaclePoint nearest_point(const Vec3& p, int obstacle) const;

  // FCL's own answer for one obstacle: fcl::distance between the obstacle's FCL shape and a
  // zero-radius fcl::Sphere at p, with the given solver and DistanceRequest::distance_tolerance.
  // For cross-checks and measurements only; nearest_points() does not use it for prisms.
  // A point inside (FCL reports no distance) gets the point itself and distance 0.
  ObstaclePoint fcl_nearest_point(const Vec3& p, int obstacle,
                                  GjkSolver solver = GjkSolver::kLibccd,
                                  double distance_tolerance = 1e-9) const;

  int size() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace erc::world
