// erc-mapgen: random narrow-space maps as scenario files (tools/research/mapgen/mapgen.h), each checked
// passable by one robot with the speed cap's margins, with an index of what was drawn.
#include <CLI/CLI.hpp>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include <spdlog/spdlog.h>

#include "agent/controller_params.h"
#include "common/cli/command_line.h"
#include "common/log.h"
#include "common/run_record.h"
#include "common/os/paths.h"
#include "common/scenario.h"
#include "tools/research/mapgen/mapgen.h"

namespace {

// "A-B" or "A" into [lo, hi].
template <class T>
void parse_range(const std::string& text, const std::string& flag, T& lo, T& hi) {
  std::istringstream in(text);
  T a{}, b{};
  char dash = 0;
  if (!(in >> a)) throw std::invalid_argument(flag + ": expected MIN-MAX or a value, found \"" + text + "\"");
  b = a;
  if (in >> dash) {
    if (dash != '-' || !(in >> b) || !in.eof()) throw std::invalid_argument(flag + ": expected MIN-MAX, found \"" + text + "\"");
  }
  if (b < a) throw std::invalid_argument(flag + ": expected MIN <= MAX, found \"" + text + "\"");
  lo = a;
  hi = b;
}

// "forest, funnel, ..., bends": every family's name, from the generator's own list.
std::string family_names() {
  std::string names;
  for (const erc::mapgen::Family f : erc::mapgen::all_families()) {
    names += (names.empty() ? "" : ", ") + std::string(erc::mapgen::family_name(f));
  }
  return names;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "erc-mapgen: draws random narrow-space maps (walled arenas: a forest of small obstacles, a funnel into a\n"
      "straight passage, an angled passage, a chain of gaps at different heights, a forest before a funnel, a\n"
      "gapped wall with robot-wide pockets beside its gap, a corridor that bends up and down) and\n"
      "writes each as a scenario with the base scenario's controller and settings, 3-12 robots in a block at the\n"
      "low-x end and the goal past the last obstacle. Every map is checked passable for one robot that keeps\n"
      "its radius plus the speed cap's margin from everything; a map that is not is drawn again from the next\n"
      "seed. Writes OUT/FAMILY-SEED.yaml and OUT/maps.csv. The same seeds give the same maps.\n"
      "Exit code: 0 written, 2 bad input or a file that cannot be written."};
  std::string out_dir, base_path, families_text = "all", robots_text, gap_text;
  int count = 10;
  std::uint64_t first_seed = 1;
  double time_limit_s = 180.0;
  erc::log::Level log_level = erc::log::Level::info;
  app.add_option("--out", out_dir, "directory for the scenario files and maps.csv")->required();
  app.add_option("--base", base_path, "the scenario whose controller, sensing, limits and run settings every map takes")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--families", families_text, "comma-separated: " + family_names() + ", or all (default)");
  app.add_option("--count", count, "maps per family (default 10)")->check(CLI::Range(1, 10000));
  app.add_option("--seed", first_seed, "the first seed tried (default 1); each map's seed is in maps.csv");
  app.add_option("--robots", robots_text, "robot count, MIN-MAX (default 3-12)");
  app.add_option("--gap", gap_text, "the narrowest free width in metres, MIN-MAX (default 1.0-2.6)");
  app.add_option("--time-limit", time_limit_s, "each scenario's time.limit_s (default 180)")->check(CLI::Range(1.0, 1e7));
  erc::cli::add_log_level_option(app, log_level);
  if (const auto rc = erc::cli::parse_command_line(app, argc, argv, "erc-mapgen", log_level)) return *rc;
  try {
    erc::mapgen::Ranges ranges;
    if (!robots_text.empty()) parse_range(robots_text, "--robots", ranges.robots_min, ranges.robots_max);
    if (!gap_text.empty()) parse_range(gap_text, "--gap", ranges.gap_min_m, ranges.gap_max_m);
    if (ranges.robots_min < 1 || ranges.robots_max > 30) throw std::invalid_argument("--robots: expected counts within 1-30");
    if (ranges.gap_min_m <= 0.0 || ranges.gap_max_m > 6.0) throw std::invalid_argument("--gap: expected widths within (0, 6] m");
    std::vector<erc::mapgen::Family> families;
    std::stringstream list(families_text);
    for (std::string name; std::getline(list, name, ',');) {
      if (name == "all") {
        for (auto f : erc::mapgen::all_families()) families.push_back(f);
      } else if (const auto f = erc::mapgen::parse_family(name)) {
        families.push_back(*f);
      } else {
        throw std::invalid_argument("--families: expected " + family_names() + " or all, found \"" + name + "\"");
      }
    }
    const erc::Scenario base = erc::load_scenario(base_path, {},
                                                  erc::agent::scenario_sources(erc::data_path("presets.yaml")));
    const double clearance = base.radius_m + erc::agent::builtin_params(base).speed_cap_margin_m;
    // Every map drawn before any file is written: a family without passable maps leaves nothing.
    std::vector<std::pair<std::string, std::string>> files;  // name, scenario
    std::string index = "file,family,seed,robots,shape,gap_m,length_m,width_m,obstacles\n";
    int written = 0, redrawn = 0;
    for (const erc::mapgen::Family family : families) {
      std::uint64_t seed = first_seed;
      for (int k = 0; k < count; ++seed) {
        const erc::mapgen::Map map = erc::mapgen::generate(family, seed, ranges);
        if (!erc::mapgen::passable(map, clearance)) {
          ++redrawn;
          if (seed - first_seed > static_cast<std::uint64_t>(count) * 20) {
            throw std::invalid_argument(std::string("no passable ") + erc::mapgen::family_name(family) +
                                        " map in 20 draws per map: widen --gap");
          }
          continue;
        }
        const std::string name = std::string(erc::mapgen::family_name(family)) + "-" + std::to_string(seed);
        files.emplace_back(name, erc::mapgen::scenario_yaml(map, base, name, time_limit_s));
        std::ostringstream row;
        row << name << ".yaml," << erc::mapgen::family_name(family) << "," << seed << "," << map.robots << ","
            << erc::to_string(map.shape) << "," << map.gap_m << "," << map.arena.x_max_m << "," << map.arena.y_max_m
            << "," << map.arena.obstacles.size() << "\n";
        index += row.str();
        ++k;
        ++written;
      }
    }
    std::filesystem::create_directories(out_dir);
    for (const auto& [name, yaml] : files) erc::write_file_atomically(out_dir + "/" + name + ".yaml", yaml);
    erc::write_file_atomically(out_dir + "/maps.csv", index);
    std::cout << "erc-mapgen: " << written << " maps in " << out_dir << " (" << redrawn
              << " drawn again: not passable with clearance " << clearance << " m)" << std::endl;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  return 0;
}
