#include "tools/monitor/dashboard.h"

#include <ncurses.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <thread>

namespace erc::monitor {
namespace {

enum Colour { kFormationC = 1, kTailgatingC, kNoneC, kAlarmC, kDimC, kObstacleC, kOkC };

int mode_colour(Mode m) {
  return m == Mode::kFormation ? kFormationC : m == Mode::kTailgating ? kTailgatingC : kNoneC;
}

std::string fmt(const char* f, double x) {
  if (!std::isfinite(x)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, f, x);
  return buf;
}

std::string right(const std::string& text, std::size_t width) {
  return text.size() >= width ? text : std::string(width - text.size(), ' ') + text;
}

const char* short_mode(Mode m) {
  return m == Mode::kFormation ? "formation" : m == Mode::kTailgating ? "tailgating" : "-";
}

// Levels for a sparkline in plain ASCII (any terminal): order 0 .. 1.
char spark(double v) {
  static const char levels[] = " .:-=+*#%@";
  const int i = std::clamp(static_cast<int>(std::lround(v * 9.0)), 0, 9);
  return levels[i];
}

}  // namespace

Dashboard::Dashboard(const Scenario* scenario, std::string source)
    : scenario_(scenario), source_(std::move(source)) {
  if (scenario_ != nullptr) {
    scene_ = std::make_unique<world::ObstacleScene>(scenario_->map.obstacles);
    x0_ = scenario_->map.x_min_m;
    x1_ = scenario_->map.x_max_m;
    y0_ = scenario_->map.y_min_m;
    y1_ = scenario_->map.y_max_m;
  }
  initscr();
  cbreak();  // Ctrl-C still interrupts
  noecho();
  keypad(stdscr, TRUE);
  curs_set(0);
  if (has_colors()) {
    start_color();
    use_default_colors();
    init_pair(kFormationC, COLOR_GREEN, -1);
    init_pair(kTailgatingC, COLOR_YELLOW, -1);
    init_pair(kNoneC, COLOR_CYAN, -1);
    init_pair(kAlarmC, COLOR_RED, -1);
    init_pair(kDimC, COLOR_BLUE, -1);
    init_pair(kObstacleC, COLOR_WHITE, -1);
    init_pair(kOkC, COLOR_GREEN, -1);
  }
}

Dashboard::~Dashboard() { endwin(); }

bool Dashboard::draw(const Snapshot& snapshot) {
  if (!paused_ || !have_last_) {
    last_ = snapshot;
    have_last_ = true;
  }
  render(last_);
  return !quit_;
}

void Dashboard::wait_key_until(std::chrono::steady_clock::time_point deadline) {
  while (!quit_) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return;
    timeout(static_cast<int>(left.count()));
    const int ch = getch();
    if (ch == ERR) return;
    switch (ch) {
      case 'q': case 'Q': quit_ = true; break;
      case 'p': case 'P': paused_ = !paused_; break;
      case 'm': case 'M': map_on_ = !map_on_; break;
      case 'l': case 'L': links_on_ = !links_on_; break;
      case '?': case 'h': help_ = !help_; break;
      case KEY_RESIZE: raster_w_ = 0; break;
      default: break;
    }
    if (have_last_) render(last_);
  }
}

void Dashboard::render(const Snapshot& s) {
  erase();
  const int rows = LINES, cols = COLS;
  const double r = scenario_ ? scenario_->radius_m : 0.3;
  int y = 0;
  // Header.
  {
    const std::string scen = s.status ? s.status->scenario : (scenario_ ? scenario_->name : "?");
    const char* clock = s.status ? (s.status->realtime ? "realtime" : "lockstep") : "?";
    std::string phase = s.status ? to_string(s.status->phase) : "waiting for world";
    if (s.status && s.status->phase == Phase::kEnded) phase += std::string(": ") + erc::to_string(s.status->outcome);
    for (char& c : phase) c = static_cast<char>(std::toupper(c));
    char line[256];
    std::snprintf(line, sizeof line, " %s  %s%s%s  t %.2f s  step %ld  robots %d/%d  %s%s", scen.c_str(),
                  clock, source_.empty() ? "" : " ", source_.c_str(), s.sim_time_s, static_cast<long>(s.step),
                  s.robots_alive, s.robots_expected, phase.c_str(), paused_ ? "  PAUSED" : "");
    attron(A_REVERSE);
    mvhline(y, 0, ' ', cols);
    mvaddnstr(y, 0, line, cols);
    attroff(A_REVERSE);
    ++y;
  }
  // Network faults open now (only in runs that have any).
  if (s.has_faults) {
    const std::string label = " faults: ";
    const std::size_t width = static_cast<std::size_t>(std::max(0, cols - static_cast<int>(label.size())));
    const bool any = !s.faults_active.empty();
    mvaddnstr(y, 0, label.c_str(), cols);
    if (any) attron(COLOR_PAIR(kTailgatingC) | A_BOLD);
    addnstr((any ? join_to_width(s.faults_active, width) : std::string("none open")).c_str(), static_cast<int>(width));
    if (any) attroff(COLOR_PAIR(kTailgatingC) | A_BOLD);
    ++y;
  }
  // Samples the checks refused (only once there are any): someone sends what must not be used.
  // Who first, then the reasons, most frequent first.
  if (s.refused > 0) {
    std::vector<std::pair<std::uint64_t, std::string>> by_count;
    for (const auto& [reason, count] : s.refused_by_reason) by_count.emplace_back(count, reason);
    std::sort(by_count.rbegin(), by_count.rend());
    std::string reasons;
    for (const auto& [count, reason] : by_count) reasons += (reasons.empty() ? "" : ", ") + reason + " " + std::to_string(count);
    std::string senders;
    for (const std::string& sender : s.refused_senders) senders += (senders.empty() ? "" : ", ") + sender;
    const std::string text = " refused " + std::to_string(s.refused) + " samples from " + senders + " (" + reasons + ")";
    attron(COLOR_PAIR(kAlarmC) | A_BOLD);
    mvaddnstr(y, 0, text.c_str(), cols);
    attroff(COLOR_PAIR(kAlarmC) | A_BOLD);
    ++y;
  }
  // Swarm.
  {
    mvprintw(y, 0, " order  polar %.3f  pairwise %.3f  run %.3f  ", s.order_polarization,
             s.order_pairwise, s.order_polarization_run);
    const int x = getcurx(stdscr);
    const int width = std::max(0, cols - x - 1);
    const std::size_t n = s.order_history.size();
    attron(COLOR_PAIR(kDimC));
    for (int i = 0; i < width && n > 0; ++i) {
      const std::size_t k = n <= static_cast<std::size_t>(width) ? (i < static_cast<int>(n) ? i : n)
                                                                  : i * n / width;
      if (k >= n) break;
      mvaddch(y, x + i, spark(s.order_history[k]));
    }
    attroff(COLOR_PAIR(kDimC));
    ++y;
    auto metric = [&](const std::string& label, double value, double limit, const char* unit) {
      addstr(label.c_str());
      const int colour = std::isfinite(value) && value < limit * 1.05 ? kAlarmC : kOkC;
      attron(COLOR_PAIR(colour) | A_BOLD);
      addstr((fmt("%.3f", value) + unit).c_str());
      attroff(COLOR_PAIR(colour) | A_BOLD);
    };
    move(y, 0);
    metric(" safety robots ", s.min_robot_distance_m, 2 * r, " m");
    metric(" min ", s.run_min_robot_distance_m, 2 * r, "");
    addstr((" /2r " + fmt("%.2f", 2 * r)).c_str());
    metric("  obstacles ", s.min_obstacle_clearance_m, r, " m");
    metric(" min ", s.run_min_obstacle_clearance_m, r, "");
    addstr((" /r " + fmt("%.2f", r)).c_str());
    ++y;
    move(y, 0);
    addstr(" swarm  collisions ");
    attron(COLOR_PAIR(s.collisions > 0 ? kAlarmC : kOkC) | A_BOLD);
    addstr(std::to_string(s.collisions).c_str());
    attroff(COLOR_PAIR(s.collisions > 0 ? kAlarmC : kOkC) | A_BOLD);
    addstr(("  formation err " + fmt("%.2f", s.formation_error_m) + " m ").c_str());
    for (Mode m : {Mode::kFormation, Mode::kTailgating, Mode::kNone}) {
      const auto it = s.modes.find(m);
      if (it == s.modes.end()) continue;
      attron(COLOR_PAIR(mode_colour(m)));
      addstr((std::string(" ") + (m == Mode::kFormation ? "F" : m == Mode::kTailgating ? "T" : "-") +
              std::to_string(it->second)).c_str());
      attroff(COLOR_PAIR(mode_colour(m)));
    }
    addstr(("  kappa min " + fmt("%.2f", s.kappa_min) + " mean " + fmt("%.2f", s.kappa_mean)).c_str());
    ++y;
  }
  // Robots.
  const int events_rows = rows >= 24 ? 4 : 2;
  const int bottom = rows - 1 - events_rows;  // rows [y, bottom) for table and map
  attron(A_BOLD);
  mvaddnstr(y++, 0, "  id mode       kappa leader speed      x      y  age ms rate Hz  loss restarts", cols);
  attroff(A_BOLD);
  // The table first; the map gets what is left (at least 4 rows, or it is not drawn).
  const bool below = map_on_ || links_on_;  // what the table leaves room for
  const int table_rows = std::min<int>(static_cast<int>(s.robots.size()),
                                       std::max(1, bottom - y - (below ? 5 : 1)));
  for (int i = 0; i < table_rows; ++i) {
    const RobotView& v = s.robots[i];
    char line[160];
    std::snprintf(line, sizeof line, "%4d %-10s %5s %6s %5s %6s %6s %7s %7s %5s %8d", v.id,
                  !v.alive ? "LOST" : v.stale ? "STALE" : short_mode(v.mode), fmt("%.2f", v.kappa).c_str(),
                  v.leader >= 0 ? std::to_string(v.leader).c_str() : "-", fmt("%.2f", v.speed_mps).c_str(),
                  fmt("%.2f", v.position.x()).c_str(), fmt("%.2f", v.position.y()).c_str(),
                  fmt("%.0f", v.age_ms).c_str(), fmt("%.1f", v.rate_hz).c_str(),
                  fmt("%.1f%%", 100 * v.loss).c_str(), v.restarts);
    const int colour = v.alive && !v.stale ? mode_colour(v.mode) : kAlarmC;
    attron(COLOR_PAIR(colour));
    mvaddnstr(y++, 0, line, cols);
    attroff(COLOR_PAIR(colour));
  }
  if (table_rows < static_cast<int>(s.robots.size())) {
    mvprintw(y++, 0, "  ... %d more robots", static_cast<int>(s.robots.size()) - table_rows);
  }
  if (links_on_ && bottom - y >= 2) {
    draw_links(s, y, bottom);
  } else if (map_on_ && bottom - y >= 3) {
    draw_map(s, y, bottom);
  }
  // Events.
  const int first = static_cast<int>(s.events.size()) - events_rows;
  for (int i = 0; i < events_rows; ++i) {
    const int k = first + i;
    if (k < 0) continue;
    const Event& e = s.events[k];
    const bool alarm = e.text.find("COLLISION") != std::string::npos || e.text.find("LOST") != std::string::npos ||
                       e.text.find(" stale ") != std::string::npos;
    if (alarm) attron(COLOR_PAIR(kAlarmC) | A_BOLD);
    mvaddnstr(bottom + i, 0, (" " + fmt("%7.2f", e.sim_s) + " s  " + e.text).c_str(), cols);
    if (alarm) attroff(COLOR_PAIR(kAlarmC) | A_BOLD);
  }
  attron(A_DIM);
  mvaddnstr(rows - 1, 0, " q quit  p pause  m map  l links  ? help", cols);
  attroff(A_DIM);
  if (help_) draw_help();
  refresh();
}

void Dashboard::draw_map(const Snapshot& s, int top, int bottom) {
  const int h = bottom - top, w = COLS;
  if (scenario_ == nullptr) {
    // No map: fit the robots.
    bool any = false;
    for (const RobotView& v : s.robots) {
      if (!any) x0_ = x1_ = v.position.x(), y0_ = y1_ = v.position.y(), any = true;
      x0_ = std::min(x0_, v.position.x()), x1_ = std::max(x1_, v.position.x());
      y0_ = std::min(y0_, v.position.y()), y1_ = std::max(y1_, v.position.y());
    }
    x0_ -= 2, x1_ += 2, y0_ -= 2, y1_ += 2;
  }
  auto cell_x = [&](double x) { return static_cast<int>(std::floor((x - x0_) / (x1_ - x0_) * w)); };
  auto cell_y = [&](double y) { return top + h - 1 - static_cast<int>(std::floor((y - y0_) / (y1_ - y0_) * h)); };
  // The arena, grown to show robots that left it (the arena has no walls of its own).
  if (scenario_ != nullptr) {
    for (const RobotView& v : s.robots) {
      const double x = v.position.x(), yv = v.position.y();
      if (x < x0_ || x > x1_ || yv < y0_ || yv > y1_) {
        x0_ = std::min(x0_, x - 1), x1_ = std::max(x1_, x + 1);
        y0_ = std::min(y0_, yv - 1), y1_ = std::max(y1_, yv + 1);
        raster_w_ = 0;
      }
    }
  }
  if (scene_ && (raster_w_ != w || raster_h_ != h)) {
    raster_w_ = w, raster_h_ = h;
    raster_.assign(static_cast<std::size_t>(w * h), ' ');
    for (int row = 0; row < h; ++row) {
      for (int col = 0; col < w; ++col) {
        const double x = x0_ + (col + 0.5) * (x1_ - x0_) / w;
        const double y = y0_ + (h - 1 - row + 0.5) * (y1_ - y0_) / h;
        if (scene_->clearance(Vec3(x, y, 0.0)) <= 0.0) raster_[row * w + col] = '#';
      }
    }
  }
  attron(COLOR_PAIR(kObstacleC) | A_DIM);
  for (int row = 0; row < h && !raster_.empty(); ++row) {
    for (int col = 0; col < w; ++col) {
      if (raster_[row * w + col] != ' ') mvaddch(top + row, col, '#');
    }
  }
  attroff(COLOR_PAIR(kObstacleC) | A_DIM);
  auto inside = [&](int cx, int cy) { return cx >= 0 && cx < w && cy >= top && cy < bottom; };
  attron(COLOR_PAIR(kDimC));
  for (const RobotView& v : s.robots) {
    for (const Vec2& p : v.trail) {
      const int cx = cell_x(p.x()), cy = cell_y(p.y());
      if (inside(cx, cy)) mvaddch(cy, cx, '.');
    }
  }
  attroff(COLOR_PAIR(kDimC));
  for (const RobotView& v : s.robots) {
    const int cx = cell_x(v.position.x()), cy = cell_y(v.position.y());
    if (!inside(cx, cy)) continue;
    const int colour = v.alive ? mode_colour(v.mode) : kAlarmC;
    attron(COLOR_PAIR(colour) | A_BOLD);
    mvaddch(cy, cx, v.alive ? static_cast<chtype>('0' + v.id % 10) : 'x');
    attroff(COLOR_PAIR(colour) | A_BOLD);
  }
}

// Rows receivers, columns senders (robots, then W the world); each cell the loss over the
// receiver's last report interval ("--" nothing sent, XX cut) and the age of the newest state.
void Dashboard::draw_links(const Snapshot& s, int top, int bottom) {
  if (s.links.empty()) {
    mvaddnstr(top, 0, " links: no link reports yet (erc/links: only runs with network faults)", COLS);
    return;
  }
  const auto order = [](int a, int b) {  // robots by id, the world last
    return (a == faults::kWorld) != (b == faults::kWorld) ? b == faults::kWorld : a < b;
  };
  std::vector<int> senders, receivers;
  for (const LinkView& l : s.links) {
    senders.push_back(l.from);
    receivers.push_back(l.to);
  }
  for (std::vector<int>* v : {&senders, &receivers}) {
    std::sort(v->begin(), v->end(), order);
    v->erase(std::unique(v->begin(), v->end()), v->end());
  }
  const auto name = [](int id) { return id == faults::kWorld ? std::string("W") : std::to_string(id); };
  const int cell = 12, label = 9;
  const int columns = std::max(0, std::min<int>(static_cast<int>(senders.size()), (COLS - label) / cell));
  attron(A_BOLD);
  mvaddnstr(top, 0, " to\\from", COLS);
  for (int c = 0; c < columns; ++c) {
    mvaddnstr(top, label + c * cell, right(name(senders[c]), 5).c_str(), cell);
  }
  attroff(A_BOLD);
  const int rows = std::min<int>(static_cast<int>(receivers.size()), bottom - top - 1);
  for (int r = 0; r < rows; ++r) {
    const int y = top + 1 + r;
    attron(A_BOLD);
    mvaddnstr(y, 0, right(name(receivers[r]), 7).c_str(), label);
    attroff(A_BOLD);
    for (int c = 0; c < columns; ++c) {
      const auto it = std::find_if(s.links.begin(), s.links.end(), [&](const LinkView& l) {
        return l.to == receivers[r] && l.from == senders[c];
      });
      if (it == s.links.end()) continue;
      const std::string loss = it->cut ? "XX" : std::isnan(it->loss_recent) ? "--" : fmt("%.0f%%", 100 * it->loss_recent);
      const std::string age = it->age_s < 0 ? "-" : it->age_s < 10 ? fmt("%.2fs", it->age_s) : fmt("%.0fs", it->age_s);
      char text[32];
      std::snprintf(text, sizeof text, "%5s %6s", loss.c_str(), age.c_str());
      const int colour = it->cut ? kAlarmC : (!std::isnan(it->loss_recent) && it->loss_recent > 0) ? kTailgatingC : kOkC;
      attron(COLOR_PAIR(colour) | (it->cut ? A_BOLD : 0));
      mvaddnstr(y, label + c * cell, text, cell);
      attroff(COLOR_PAIR(colour) | (it->cut ? A_BOLD : 0));
    }
  }
}

void Dashboard::draw_help() {
  const char* lines[] = {
      " erc-monitor keys ",
      "  q   quit (the swarm goes on)",
      "  p   pause / resume the display",
      "  m   map on / off",
      "  l   link matrix on / off (instead of the map):",
      "      loss over the last report, age of the",
      "      newest state; XX cut (partitioned)",
      "  ?   this help",
      " Map: digits are robots (green formation,",
      " yellow tailgating, red x lost), # obstacles,",
      " STALE: no state for --stale-after.",
      " dots recent trails. Distances turn red",
      " within 5 % of contact (2r, r).",
  };
  const int h = sizeof lines / sizeof lines[0], w = 48;
  const int top = std::max(0, (LINES - h) / 2), left = std::max(0, (COLS - w) / 2);
  attron(A_REVERSE);
  for (int i = 0; i < h; ++i) {
    mvhline(top + i, left, ' ', w);
    mvaddnstr(top + i, left, lines[i], w);
  }
  attroff(A_REVERSE);
}

}  // namespace erc::monitor
