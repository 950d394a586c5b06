// Cost of ObstacleScene queries for one robot on the paper's map, and (printed first) FCL's own
// GJK error on the map's prisms against the closed form, per solver and distance_tolerance.
//
//   obstacle_scene_bench [--no_error_table] [benchmark flags]
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "world/obstacle_scene.h"

namespace {

using erc::Obstacle;
using erc::ObstacleKind;
using erc::Vec2;
using erc::Vec3;
using erc::world::GjkSolver;
using erc::world::ObstacleScene;

Obstacle polygon(std::vector<Vec2> vertices) {
  Obstacle o;
  o.kind = ObstacleKind::kPolygon;
  o.polygon = std::move(vertices);
  o.z_min_m = -1;
  o.z_max_m = 3;
  return o;
}

std::vector<Obstacle> paper_map() {
  return {
      polygon({{-5, 3}, {-5.5, 3.5}, {-4.5, 4}, {-4, 3}}),
      polygon({{-10, 0.7}, {-9.5, 1.5}, {-8.5, 1.9}, {-9, 0.7}}),
      polygon({{-12, 5}, {-11.5, 4.5}, {-10.5, 4.7}, {-11.5, 5.5}}),
      polygon({{-3, 0.5}, {-2.5, 1}, {-1.5, 1.2}, {-2, 0.1}}),
      polygon({{0, 0}, {5, 3}, {15, 3}, {20, 0}}),
      polygon({{0, 6.5}, {10, 4}, {15, 4}, {20, 6.5}}),
  };
}

// Robot centres in the arena (z = 0), away from the obstacles' insides.
std::vector<Vec3> robot_positions(const ObstacleScene& scene, int count) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> ux(-20, 25), uy(0, 6.5);
  std::vector<Vec3> out;
  while (static_cast<int>(out.size()) < count) {
    const Vec3 p(ux(rng), uy(rng), 0);
    if (scene.clearance(p) > 0.3) out.push_back(p);
  }
  return out;
}

const ObstacleScene& map_scene() {
  static const ObstacleScene scene(paper_map());
  return scene;
}

const std::vector<Vec3>& positions() {
  static const std::vector<Vec3> p = robot_positions(map_scene(), 1024);
  return p;
}

void BM_NearestPoints(benchmark::State& state, double range_m) {
  const ObstacleScene& scene = map_scene();
  const auto& ps = positions();
  std::size_t k = 0, found = 0;
  for (auto _ : state) {
    auto points = scene.nearest_points(ps[k++ % ps.size()], range_m);
    found += points.size();
    benchmark::DoNotOptimize(points.data());
  }
  state.counters["obstacles_per_query"] =
      static_cast<double>(found) / static_cast<double>(state.iterations());
}
BENCHMARK_CAPTURE(BM_NearestPoints, range_3m, 3.0);
BENCHMARK_CAPTURE(BM_NearestPoints, unlimited, std::numeric_limits<double>::infinity());

void BM_Clearance(benchmark::State& state) {
  const ObstacleScene& scene = map_scene();
  const auto& ps = positions();
  std::size_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(scene.clearance(ps[k++ % ps.size()]));
}
BENCHMARK(BM_Clearance);

// For comparison: FCL's GJK narrowphase on all six prisms (what nearest_points would cost if it
// used fcl::distance on the fcl::Convexd shapes instead of the closed form).
void BM_FclAllPrisms(benchmark::State& state, GjkSolver solver) {
  const ObstacleScene& scene = map_scene();
  const auto& ps = positions();
  std::size_t k = 0;
  for (auto _ : state) {
    const Vec3& p = ps[k++ % ps.size()];
    for (int i = 0; i < scene.size(); ++i) {
      benchmark::DoNotOptimize(scene.fcl_nearest_point(p, i, solver, 1e-9));
    }
  }
}
BENCHMARK_CAPTURE(BM_FclAllPrisms, libccd, GjkSolver::kLibccd);
BENCHMARK_CAPTURE(BM_FclAllPrisms, indep, GjkSolver::kIndep);

void BM_BuildScene(benchmark::State& state) {
  const auto map = paper_map();
  for (auto _ : state) {
    ObstacleScene scene(map);
    benchmark::DoNotOptimize(scene.size());
  }
}
BENCHMARK(BM_BuildScene);

// Max error of FCL's answer (zero-radius sphere at the query point) against the closed form,
// over points outside the prisms: near the map with z uniform in [-1, 3], near the map on the
// planes z = 0 and z = 1 (the middle of [-1, 3]), and 100 m away.
void print_error_table() {
  const ObstacleScene& scene = map_scene();
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> ux(-20, 25), uy(-2, 8.5), uz(-1, 3), ua(0, 6.283185307);
  const char* names[] = {"z~U[-1,3]", "z=0", "z=1 (mid)", "100 m"};
  std::vector<Vec3> sets[4];
  for (int k = 0; k < 3000; ++k) {
    const double x = ux(rng), y = uy(rng), z = uz(rng), a = ua(rng);
    sets[0].emplace_back(x, y, z);
    sets[1].emplace_back(x, y, 0.0);
    sets[2].emplace_back(x, y, 1.0);
    sets[3].emplace_back(100 * std::cos(a), 3 + 100 * std::sin(a), z);
  }
  std::printf("FCL fcl::distance(Convexd prism, Sphered(0) at p) vs closed form on the paper map:\n"
              "max nearest-point error [m] (max distance error [m]) over 3000 points x 6 prisms\n");
  std::printf("%-7s %-6s", "solver", "tol");
  for (const char* n : names) std::printf(" | %-21s", n);
  std::printf("\n");
  for (GjkSolver solver : {GjkSolver::kLibccd, GjkSolver::kIndep}) {
    for (double tol : {1e-6, 1e-9, 1e-12, 1e-15}) {
      std::printf("%-7s %-6.0e", solver == GjkSolver::kLibccd ? "libccd" : "indep", tol);
      int failed = 0;
      for (const auto& set : sets) {
        double ep = 0, ed = 0;
        for (const Vec3& q : set) {
          for (int i = 0; i < scene.size(); ++i) {
            const auto exact = scene.nearest_point(q, i);
            if (exact.distance_m == 0) continue;
            const auto f = scene.fcl_nearest_point(q, i, solver, tol);
            if (f.distance_m == 0) {
              ++failed;
              continue;
            }
            ed = std::max(ed, std::abs(f.distance_m - exact.distance_m));
            ep = std::max(ep, (f.point - exact.point).norm());
          }
        }
        std::printf(" | %-9.2e (%-9.2e)", ep, ed);
      }
      if (failed) std::printf("  %d queries without a distance", failed);
      std::printf("\n");
    }
  }
  std::printf("\n");
}

}  // namespace

int main(int argc, char** argv) {
  bool table = true;
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i) {
    if (std::strcmp(argv[i], "--no_error_table") == 0) {
      table = false;
    } else {
      args.push_back(argv[i]);
    }
  }
  if (table) print_error_table();
  int n = static_cast<int>(args.size());
  benchmark::Initialize(&n, args.data());
  if (benchmark::ReportUnrecognizedArguments(n, args.data())) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
