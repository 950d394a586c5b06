// Random narrow-space maps for benchmarking a swarm's controller beyond the paper's map: walled
// arenas with a forest of small obstacles, a funnel into a straight passage, an angled passage,
// a chain of gaps at different heights, a forest before a funnel, a gapped wall with pockets
// (robot-wide cul-de-sacs) beside its gap, or a corridor that bends up and down. Each map is drawn from a
// seed (the same seed, the same map), checked to be passable by one robot with the speed cap's
// margins, and written as a scenario. Pure: no DDS, no files.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/geometry.h"
#include "common/scenario.h"

namespace erc::mapgen {

enum class Family { kForest, kFunnel, kAngled, kChain, kForestFunnel, kPocket, kBends };
// "forest", "funnel", "angled", "chain", "forest_funnel", "pocket", "bends"
const char* family_name(Family family);
std::optional<Family> parse_family(std::string_view name);
std::vector<Family> all_families();

// What the maps are drawn from (every value uniformly within its range).
struct Ranges {
  int robots_min = 3, robots_max = 12;
  // The narrowest free width on the way to the goal (a pocket's cul-de-sac may be narrower).
  double gap_min_m = 1.0, gap_max_m = 2.6;
  double arena_length_min_m = 40.0, arena_length_max_m = 50.0;
  double arena_width_min_m = 9.0, arena_width_max_m = 14.0;
  double passage_length_min_m = 2.0, passage_length_max_m = 8.0;
  double funnel_length_min_m = 3.0, funnel_length_max_m = 8.0;  // mouth to passage
  double angle_min_deg = 15.0, angle_max_deg = 40.0;  // angled: the passage's turn from x
  int chain_min = 2, chain_max = 3;                   // chain: gaps in a row
  double pocket_width_min_m = 0.9, pocket_width_max_m = 1.6;  // pocket: a cul-de-sac's width
  double pocket_depth_min_m = 1.0, pocket_depth_max_m = 3.0;  // and its depth from the wall
  int bends_min = 3, bends_max = 4;                   // bends: the corridor's turns
  int trees_min = 8, trees_max = 30;                  // forest: obstacles
  double tree_radius_min_m = 0.2, tree_radius_max_m = 0.7;
};

struct Map {
  Family family = Family::kFunnel;
  std::uint64_t seed = 0;
  int robots = 0;
  TaskShape shape = TaskShape::kPolygon;  // polygon or vshape
  double gap_m = 0.0;  // the narrowest free width drawn for it
  MapSpec arena;       // walls on
  std::vector<Vec3> starts;
  double goal_x_m = 0.0;
};

// Map number `seed` of `family`. Deterministic across runs and machines (its own random
// stream, not the standard distributions, whose results are the library's choice).
Map generate(Family family, std::uint64_t seed, const Ranges& ranges = {});

// 2D distance from p to an obstacle's footprint in the xy plane (negative inside); boxes,
// cylinders and polygons (the generator's kinds).
double footprint_distance(const Obstacle& obstacle, const Vec2& p);

// Passable for one robot that keeps `clearance_m` (its radius and the speed cap's margin) from
// every obstacle and wall: on a grid of `cell_m` cells, a path of free cells (4-neighbours)
// leads from the cell of every start to a cell past the goal.
bool passable(const Map& map, double clearance_m, double cell_m = 0.05);

// The scenario of `map`: `base`'s controller, sensing, limits, time step and run settings with
// this map, these robots and this goal, named `name`, `time_limit_s` long. Validated by the
// scenario loader (throws ScenarioError when not valid).
std::string scenario_yaml(const Map& map, const Scenario& base, const std::string& name, double time_limit_s);

}  // namespace erc::mapgen
