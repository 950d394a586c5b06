#include "world/obstacle_scene.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>

namespace erc::world {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Ranges above this are treated as unlimited (no broadphase: its AABB arithmetic would overflow).
constexpr double kUnlimitedRange = 1e15;

double cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

// A convex polygon extruded over [z_min, z_max], counter-clockwise, with its edges precomputed.
struct Prism {
  std::vector<Vec2> v;       // vertices, counter-clockwise
  std::vector<Vec2> e;       // e[i] = v[i+1] - v[i]
  std::vector<double> e2;    // |e[i]|^2 > 0
  // The same polygon in the order the scenario lists it, for the nearest-point arithmetic:
  // a + t (b - a) rounds differently when an edge runs the other way, and a robot straight
  // above a wall's horizontal edge is "ahead" of it or not by that rounding. Keeping the
  // given order makes the results equal the published implementation's to the last bit.
  std::vector<Vec2> g, ge;
  std::vector<double> ge2;
  double z_min = 0, z_max = 0;
};

// Closest point of the solid prism to p. Exact up to rounding: the prism is the Cartesian
// product of the polygon and [z_min, z_max], so its closest point is the product of the closest
// points: z clamped, (x, y) itself when inside the polygon, else the nearest boundary point.
Vec3 prism_nearest(const Prism& pr, const Vec3& p) {
  const double z = std::clamp(p.z(), pr.z_min, pr.z_max);
  const Vec2 q = p.head<2>();
  const std::size_t n = pr.v.size();
  bool inside = true;
  for (std::size_t i = 0; i < n; ++i) {
    if (cross2(pr.e[i], q - pr.v[i]) < 0) {
      inside = false;
      break;
    }
  }
  if (inside) return Vec3(q.x(), q.y(), z);
  // For each edge: the perpendicular foot when it falls within the edge, else the nearer
  // endpoint; the closest over the edges (the first one on an exact tie).
  Vec2 best = pr.g[0];
  double best_d2 = kInf;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& a = pr.g[i];
    const double t = (q - a).dot(pr.ge[i]) / pr.ge2[i];
    Vec2 c;
    if (t <= 0) {
      c = a;
    } else if (t >= 1) {
      c = pr.g[(i + 1) % n];
    } else {
      c = a + t * pr.ge[i];
    }
    const double d2 = (q - c).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best = c;
    }
  }
  return Vec3(best.x(), best.y(), z);
}

std::string describe(int index, const Obstacle& o) {
  std::string s = "obstacle " + std::to_string(index);
  if (!o.name.empty()) s += " (" + o.name + ")";
  return s;
}

[[noreturn]] void invalid(int index, const Obstacle& o, const std::string& what) {
  throw std::invalid_argument("ObstacleScene: " + describe(index, o) + ": " + what);
}

bool finite3(const Vec3& v) { return v.allFinite(); }

// Validates and normalises a polygon obstacle: consecutive duplicates dropped, counter-clockwise,
// convex (collinear vertices allowed) and simple (total turning 2*pi).
Prism make_prism(int index, const Obstacle& o) {
  if (!std::isfinite(o.z_min_m) || !std::isfinite(o.z_max_m) || !(o.z_min_m < o.z_max_m)) {
    invalid(index, o, "needs finite z_min_m < z_max_m");
  }
  Prism pr;
  pr.z_min = o.z_min_m;
  pr.z_max = o.z_max_m;
  for (const Vec2& v : o.polygon) {
    if (!v.allFinite()) invalid(index, o, "polygon vertex is not finite");
    if (pr.v.empty() || v != pr.v.back()) pr.v.push_back(v);
  }
  while (pr.v.size() > 1 && pr.v.front() == pr.v.back()) pr.v.pop_back();
  const std::size_t n = pr.v.size();
  if (n < 3) invalid(index, o, "polygon needs at least 3 distinct vertices");

  double area2 = 0;  // twice the signed area
  for (std::size_t i = 0; i < n; ++i) area2 += cross2(pr.v[i], pr.v[(i + 1) % n]);
  pr.g = pr.v;
  if (area2 < 0) {
    std::reverse(pr.v.begin(), pr.v.end());
    area2 = -area2;
  }
  double extent = 0;
  for (const Vec2& v : pr.v) extent = std::max(extent, (v - pr.v[0]).norm());
  if (!(area2 > 1e-12 * extent * extent)) invalid(index, o, "polygon has zero area");

  pr.e.resize(n);
  pr.e2.resize(n);
  pr.ge.resize(n);
  pr.ge2.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    pr.e[i] = pr.v[(i + 1) % n] - pr.v[i];
    pr.e2[i] = pr.e[i].squaredNorm();
    pr.ge[i] = pr.g[(i + 1) % n] - pr.g[i];
    pr.ge2[i] = pr.ge[i].squaredNorm();
  }
  double turning = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& a = pr.e[i];
    const Vec2& b = pr.e[(i + 1) % n];
    const double c = cross2(a, b);
    if (c < -1e-9 * std::sqrt(pr.e2[i] * pr.e2[(i + 1) % n])) {
      invalid(index, o, "polygon is not convex (vertex " + std::to_string((i + 1) % n) + ")");
    }
    turning += std::atan2(c, a.dot(b));
  }
  if (std::abs(turning - 2 * std::numbers::pi) > 1e-6) {
    invalid(index, o, "polygon is not simple (it winds more than once)");
  }
  return pr;
}

// The prism as an fcl::Convexd in world coordinates: vertices 0..n-1 at z_min, n..2n-1 at
// z_max; faces in FCL 0.7's flat format [count, i0, i1, ...] wound counter-clockwise seen from
// outside (outward normals).
std::shared_ptr<fcl::Convexd> make_convex(const Prism& pr) {
  const int n = static_cast<int>(pr.v.size());
  auto vertices = std::make_shared<std::vector<fcl::Vector3d>>();
  vertices->reserve(2 * n);
  for (const Vec2& v : pr.v) vertices->emplace_back(v.x(), v.y(), pr.z_min);
  for (const Vec2& v : pr.v) vertices->emplace_back(v.x(), v.y(), pr.z_max);
  auto faces = std::make_shared<std::vector<int>>();
  faces->reserve(2 * (n + 1) + 5 * n);
  faces->push_back(n);  // bottom, normal -z: clockwise seen from above
  for (int i = n - 1; i >= 0; --i) faces->push_back(i);
  faces->push_back(n);  // top, normal +z
  for (int i = 0; i < n; ++i) faces->push_back(n + i);
  for (int i = 0; i < n; ++i) {  // side under edge i -> i+1, normal (e.y, -e.x, 0)
    const int j = (i + 1) % n;
    faces->insert(faces->end(), {4, i, j, n + j, n + i});
  }
  const int num_faces = n + 2;

  // Self-check of the winding: every face normal must point away from the interior.
  Vec3 interior = Vec3::Zero();
  for (const auto& v : *vertices) interior += v;
  interior /= static_cast<double>(vertices->size());
  std::size_t k = 0;
  for (int f = 0; f < num_faces; ++f) {
    const int count = (*faces)[k];
    Vec3 normal = Vec3::Zero();  // Newell's method
    Vec3 centroid = Vec3::Zero();
    for (int m = 0; m < count; ++m) {
      const Vec3& a = (*vertices)[(*faces)[k + 1 + m]];
      const Vec3& b = (*vertices)[(*faces)[k + 1 + (m + 1) % count]];
      normal += a.cross(b);
      centroid += a;
    }
    centroid /= count;
    if (!(normal.dot(centroid - interior) > 0)) {
      throw std::logic_error("ObstacleScene: internal error: prism face wound inward");
    }
    k += count + 1;
  }
  return std::make_shared<fcl::Convexd>(vertices, num_faces, faces, /*throw_if_invalid=*/true);
}

fcl::Transform3d translation(const Vec3& t) {
  fcl::Transform3d tf = fcl::Transform3d::Identity();
  tf.translation() = t;
  return tf;
}

// A non-owning shared_ptr (aliasing constructor, empty owner): lets a query geometry on the
// stack be handed to fcl::CollisionObject without a heap allocation. It must outlive the object.
std::shared_ptr<fcl::CollisionGeometryd> unowned(fcl::CollisionGeometryd* geometry) {
  return std::shared_ptr<fcl::CollisionGeometryd>(std::shared_ptr<void>(), geometry);
}

int index_of(const fcl::CollisionObjectd* o) {
  return static_cast<int>(reinterpret_cast<std::intptr_t>(o->getUserData()));
}

}  // namespace

struct ObstacleScene::Impl {
  struct Entry {
    ObstacleKind kind = ObstacleKind::kPolygon;
    Prism prism;  // kPolygon only
    std::shared_ptr<fcl::CollisionGeometryd> geometry;
    fcl::Transform3d tf = fcl::Transform3d::Identity();
    std::unique_ptr<fcl::CollisionObjectd> object;
  };
  std::vector<Entry> entries;
  fcl::DynamicAABBTreeCollisionManagerd manager;
  // A zero-radius sphere: the query point, as FCL's narrowphase sees it. Only ever used through
  // const pointers (fcl::distance), so sharing it between threads is safe.
  std::shared_ptr<const fcl::Sphered> point = std::make_shared<const fcl::Sphered>(0.0);

  ObstaclePoint fcl_point(const Vec3& p, int i, fcl::GJKSolverType solver,
                          double tolerance) const {
    const Entry& en = entries[i];
    fcl::DistanceRequestd request(/*enable_nearest_points=*/true,
                                  /*enable_signed_distance=*/false, /*rel_err=*/0.0,
                                  /*abs_err=*/0.0, tolerance, solver);
    fcl::DistanceResultd result;
    const double d =
        fcl::distance(en.geometry.get(), en.tf, point.get(), translation(p), request, result);
    ObstaclePoint out;
    out.obstacle = i;
    if (d < 0) {  // intersecting: p inside or on the surface
      out.point = p;
      out.distance_m = 0;
    } else {
      out.point = result.nearest_points[0];
      out.distance_m = (out.point - p).norm();
    }
    return out;
  }

  ObstaclePoint exact(const Vec3& p, int i) const {
    const Entry& en = entries[i];
    if (en.kind != ObstacleKind::kPolygon) {
      // fcl's sphere-box, sphere-cylinder and sphere-sphere distances are closed-form (the
      // solver and its tolerance play no part).
      return fcl_point(p, i, fcl::GST_LIBCCD, 1e-9);
    }
    ObstaclePoint out;
    out.obstacle = i;
    out.point = prism_nearest(en.prism, p);
    out.distance_m = (out.point - p).norm();
    return out;
  }
};

namespace {

bool collect_candidate(fcl::CollisionObjectd* tree_object, fcl::CollisionObjectd* /*query*/,
                       void* data) {
  static_cast<std::vector<int>*>(data)->push_back(index_of(tree_object));
  return false;  // keep going
}

struct ClearanceSearch {
  const ObstacleScene* scene = nullptr;
  Vec3 p = Vec3::Zero();
  double best = kInf;
  int best_index = -1;
};

bool clearance_step(fcl::CollisionObjectd* tree_object, fcl::CollisionObjectd* /*query*/,
                    void* data, double& min_dist) {
  auto* s = static_cast<ClearanceSearch*>(data);
  const int i = index_of(tree_object);
  const double d = s->scene->nearest_point(s->p, i).distance_m;
  if (d < s->best || (d == s->best && i < s->best_index)) {
    s->best = d;
    s->best_index = i;
  }
  // The tree skips subtrees whose AABB distance is >= min_dist. A little slack keeps near-ties
  // (and AABB rounding) in, so the lowest index wins a tie.
  min_dist = s->best + 1e-9 * (1 + s->best);
  return false;
}

}  // namespace

ObstacleScene::ObstacleScene(const std::vector<Obstacle>& obstacles)
    : impl_(std::make_unique<Impl>()) {
  auto& entries = impl_->entries;
  entries.reserve(obstacles.size());
  for (std::size_t k = 0; k < obstacles.size(); ++k) {
    const int i = static_cast<int>(k);
    const Obstacle& o = obstacles[k];
    Impl::Entry en;
    en.kind = o.kind;
    switch (o.kind) {
      case ObstacleKind::kPolygon:
        en.prism = make_prism(i, o);
        en.geometry = make_convex(en.prism);
        break;
      case ObstacleKind::kBox:
        if (!finite3(o.center) || !finite3(o.size_m) || !(o.size_m.minCoeff() > 0)) {
          invalid(i, o, "box needs a finite center and positive size_m");
        }
        en.geometry = std::make_shared<fcl::Boxd>(o.size_m);
        en.tf = translation(o.center);
        break;
      case ObstacleKind::kCylinder:
        if (!finite3(o.center) || !std::isfinite(o.radius_m) || !std::isfinite(o.height_m) ||
            !(o.radius_m > 0) || !(o.height_m > 0)) {
          invalid(i, o, "cylinder needs a finite center, positive radius_m and height_m");
        }
        en.geometry = std::make_shared<fcl::Cylinderd>(o.radius_m, o.height_m);
        en.tf = translation(o.center);
        break;
      case ObstacleKind::kSphere:
        if (!finite3(o.center) || !std::isfinite(o.radius_m) || !(o.radius_m > 0)) {
          invalid(i, o, "sphere needs a finite center and positive radius_m");
        }
        en.geometry = std::make_shared<fcl::Sphered>(o.radius_m);
        en.tf = translation(o.center);
        break;
      default:
        invalid(i, o, "unknown obstacle kind");
    }
    en.object = std::make_unique<fcl::CollisionObjectd>(en.geometry, en.tf);  // computes AABB
    en.object->setUserData(reinterpret_cast<void*>(static_cast<std::intptr_t>(i)));
    entries.push_back(std::move(en));
  }
  std::vector<fcl::CollisionObjectd*> objects;
  objects.reserve(entries.size());
  for (auto& en : entries) objects.push_back(en.object.get());
  impl_->manager.registerObjects(objects);
  impl_->manager.setup();
}

ObstacleScene::~ObstacleScene() = default;
ObstacleScene::ObstacleScene(ObstacleScene&&) noexcept = default;
ObstacleScene& ObstacleScene::operator=(ObstacleScene&&) noexcept = default;

int ObstacleScene::size() const {
  return impl_ ? static_cast<int>(impl_->entries.size()) : 0;
}

std::vector<ObstaclePoint> ObstacleScene::nearest_points(const Vec3& p, double range_m) const {
  std::vector<ObstaclePoint> out;
  const int n = size();
  if (n == 0 || !(range_m >= 0)) return out;  // also NaN
  std::vector<int> candidates;
  if (range_m > kUnlimitedRange) {
    candidates.resize(n);
    for (int i = 0; i < n; ++i) candidates[i] = i;
  } else {
    // Broadphase: obstacles whose AABB meets the AABB of the sphere of radius range_m around
    // p. Inflated a little so that rounding never drops an obstacle at exactly range_m; the
    // exact test below decides.
    fcl::Sphered sphere(range_m * (1 + 1e-12) + 1e-9);
    fcl::CollisionObjectd query(unowned(&sphere), translation(p));
    candidates.reserve(n);
    impl_->manager.collide(&query, &candidates, collect_candidate);
    std::sort(candidates.begin(), candidates.end());
  }
  out.reserve(candidates.size());
  for (int i : candidates) {
    ObstaclePoint np = impl_->exact(p, i);
    if (np.distance_m <= range_m) out.push_back(np);
  }
  return out;
}

double ObstacleScene::clearance(const Vec3& p, int* nearest_obstacle) const {
  ClearanceSearch s;
  if (size() > 0) {
    s.scene = this;
    s.p = p;
    fcl::Sphered point(0.0);
    fcl::CollisionObjectd query(unowned(&point), translation(p));
    impl_->manager.distance(&query, &s, clearance_step);
  }
  if (nearest_obstacle != nullptr) *nearest_obstacle = s.best_index;
  return s.best;
}

ObstaclePoint ObstacleScene::nearest_point(const Vec3& p, int obstacle) const {
  if (obstacle < 0 || obstacle >= size()) {
    throw std::out_of_range("ObstacleScene::nearest_point: no obstacle " +
                            std::to_string(obstacle));
  }
  return impl_->exact(p, obstacle);
}

ObstaclePoint ObstacleScene::fcl_nearest_point(const Vec3& p, int obstacle, GjkSolver solver,
                                               double distance_tolerance) const {
  if (obstacle < 0 || obstacle >= size()) {
    throw std::out_of_range("ObstacleScene::fcl_nearest_point: no obstacle " +
                            std::to_string(obstacle));
  }
  return impl_->fcl_point(p, obstacle,
                          solver == GjkSolver::kLibccd ? fcl::GST_LIBCCD : fcl::GST_INDEP,
                          distance_tolerance);
}

}  // namespace erc::world
