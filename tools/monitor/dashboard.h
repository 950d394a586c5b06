// The terminal dashboard of erc-monitor (ncurses). Draws snapshots; handles q, p, m, ?.
#pragma once

#include <chrono>
#include <memory>
#include <vector>

#include "common/scenario.h"
#include "tools/monitor/monitor_model.h"
#include "world/obstacle_scene.h"

namespace erc::monitor {

class Dashboard {
 public:
  // `scenario` (may be null) gives the map and the limits 2r and r.
  explicit Dashboard(const Scenario* scenario);
  ~Dashboard();
  Dashboard(const Dashboard&) = delete;
  Dashboard& operator=(const Dashboard&) = delete;

  // Draws (unless paused); false once the user asked to quit.
  bool draw(const Snapshot& snapshot);
  // Handles keys until `deadline`.
  void wait_key_until(std::chrono::steady_clock::time_point deadline);

 private:
  void render(const Snapshot& s);
  void draw_map(const Snapshot& s, int top, int bottom);
  void draw_help();

  const Scenario* scenario_;
  std::unique_ptr<world::ObstacleScene> scene_;
  bool quit_ = false, paused_ = false, map_on_ = true, help_ = false;
  Snapshot last_;
  bool have_last_ = false;
  // Obstacle raster of the map area, rebuilt when the terminal size changes.
  int raster_w_ = 0, raster_h_ = 0;
  std::vector<char> raster_;
  double x0_ = 0, x1_ = 1, y0_ = 0, y1_ = 1;
};

}  // namespace erc::monitor
