// The terminal dashboard of erc-monitor (ncurses). Draws snapshots; handles q, p, m, l, ?.
#pragma once

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "common/scenario.h"
#include "tools/monitor/monitor_model.h"
#include "world/obstacle_scene.h"

namespace erc::monitor {

class Dashboard {
 public:
  // `scenario` (may be null) gives the map and the limits 2r and r; `source` (may be empty)
  // names where the data comes from when it is not a live swarm, e.g. "REPLAY x2".
  explicit Dashboard(const Scenario* scenario, std::string source = "");
  ~Dashboard();
  Dashboard(const Dashboard&) = delete;
  Dashboard& operator=(const Dashboard&) = delete;

  // Draws (unless paused); false once the user asked to quit.
  bool draw(const Snapshot& snapshot);
  // Handles keys until `deadline`.
  void wait_key_until(std::chrono::steady_clock::time_point deadline);
  bool paused() const { return paused_; }

 private:
  void render(const Snapshot& s);
  void draw_map(const Snapshot& s, int top, int bottom);
  void draw_links(const Snapshot& s, int top, int bottom);
  void draw_help();

  const Scenario* scenario_;
  std::string source_;
  std::unique_ptr<world::ObstacleScene> scene_;
  bool quit_ = false, paused_ = false, map_on_ = true, links_on_ = false, help_ = false;
  Snapshot last_;
  bool have_last_ = false;
  // Obstacle raster of the map area, rebuilt when the terminal size changes.
  int raster_w_ = 0, raster_h_ = 0;
  std::vector<char> raster_;
  double x0_ = 0, x1_ = 1, y0_ = 0, y1_ = 1;
};

}  // namespace erc::monitor
