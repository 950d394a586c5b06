// Liveness addition to ERC (controller.stall_escape): a robot that has stopped making progress
// along u_ref escapes by following the boundary of the obstacle in front of it, as a bug
// algorithm does, until it is past the place where it stopped. Every robot decides alone from
// its own odometry and scan; the peers take no part but through their own escapes and the usual
// avoidance terms.
//
// The trap it gets out of: in front of a wall or an obstacle whose opening lies to one side, the
// migration term, the obstacle term and the formation term cancel, and the paper's controller
// (a potential field there) stays put for good.
//
// With controller.pocket_escape it also gets out of a pocket, a cul-de-sac about a robot wide,
// where the sweep from side to side finds a dead end both ways: it follows the boundary on one
// hand back out along the pocket's side.
#pragma once

#include <deque>
#include <limits>
#include <optional>
#include <vector>

#include "agent/controller.h"

namespace erc::agent {

// Which way the escape goes along the obstacle: toward the left of u_ref (+1) or its right (-1).
// Toward the side whose nearest obstacle point ahead is farther away (the opening is more likely
// there); away from the only side that has one; left when neither has.
int escape_side(const Observation& obs, const ControllerContext& ctx);

// The escape's direction of travel: the tangent of the boundary at the nearest obstacle point
// that goes toward `side`, turning forward (along u_ref) where the tangent is square to that
// side; `side` times the left of u_ref when no obstacle is in range. Unit.
Vec3 boundary_tangent(const Observation& obs, const ControllerContext& ctx, int side);

// The direction that follows a boundary as a wall follower does, the boundary kept on one hand:
// hand -1 on the robot's left, +1 on its right, so that facing a wall across u_ref, hand h first
// goes toward h times the left of u_ref (as `side` does for boundary_tangent). The boundary is
// that of the nearest obstacle point on the hand's side of `heading` (the direction it went
// last) or ahead of it; of the nearest of all when there is none. Unlike boundary_tangent it
// never turns forward on its own: along a pocket's side it goes back out, and around the side's
// end. Beyond kFollowDistanceM from the point it also steers toward it (around a convex
// corner). Nothing in range: along u_ref. Unit.
Vec3 boundary_hand_tangent(const Observation& obs, const ControllerContext& ctx, int hand, const Vec3& heading);
// Closed in by obstacles as at the bottom of a pocket: not clear_ahead, and obstacle points
// between r and kPocketSideM across u_ref on both sides, beside the robot (within r of it along
// u_ref: a pocket's sides run along its whole depth, while the corners of an angled or bent
// passage's mouth lie ahead).
bool enclosed(const Observation& obs, const ControllerContext& ctx);
constexpr double kPocketSideM = 1.3;
// The side toward which the peers ahead of the robot (further along u_ref by more than its
// body) are, on average across u_ref; `fallback` when none is.
int side_of_peers_ahead(const Observation& obs, const ControllerContext& ctx, int fallback);
constexpr double kFollowDistanceM = 0.9;
// A robot following a boundary that a peer this near holds up waits for it instead of turning
// back (StallEscape).
constexpr double kPeerHoldM = 1.5;

// How far ahead an escaping robot looks for an opening.
constexpr double kEscapeLookaheadM = 2.0;
// Once the way ahead was clear, the escaping robot holds that lane (steering back to it at this
// gain, 1/s) for this long since it was last clear, then sweeps the boundary again.
constexpr double kOpeningHoldS = 2.0;
constexpr double kOpeningGain = 2.0;
// No sensed obstacle point ahead within kEscapeLookaheadM in the lane of the robot's body and the
// speed cap's margin (|offset across u_ref| < r + m): an escaping robot goes straight on there.
bool clear_ahead(const Observation& obs, const ControllerContext& ctx);

struct EscapeStep {
  Vec3 velocity = Vec3::Zero();  // replaces migration and formation/tailgating
  // Straight on through an opening (clear_ahead): the obstacle term keeps only its part across
  // u_ref. The two sides of a narrow opening within r_a push the robot back harder than v_ref
  // pushes it on (the trap before a gap), while the speed cap alone keeps contact impossible.
  bool through_opening = false;
};

class StallEscape {
 public:
  // Feed one observation. Returns what the robot does instead of migration and formation or
  // tailgating while it escapes (the avoidance terms and the speed cap stay), nothing otherwise.
  //   stalled: over the last stall_window_s, less than stall_progress_m of progress along u_ref;
  //   escape: v_ref along u_ref where clear_ahead (an opening, the bug algorithms' leave
  //           condition), holding that lane for kOpeningHoldS after it was last clear; else
  //           v_ref along boundary_tangent plus v_ref / 2 along u_ref;
  //   dead end: while escaping, less than stall_progress_m of motion across u_ref over a window:
  //           the other side;
  //   pocket: with pocket_escape, the second dead end where the robot is enclosed (both sides
  //           and the way ahead closed by obstacles, not by peers): the robot follows the
  //           boundary with it on one hand (boundary_hand_tangent) at half v_ref, along the
  //           pocket's side and around its end, the hand turning it first toward where the
  //           peers ahead of it are; openings in the lanes of its dead ends do not count;
  //           less than stall_progress_m of motion at all over a window, with no peer within
  //           kPeerHoldM: the other hand; out of those lanes: the sweep again, toward the side
  //           it went (the pocket is behind it);
  //   done:   escape_exit_m past the furthest point along u_ref reached before the stall;
  //           with wait_past_narrow, past the goal line too (and no stall there: the robot has
  //           arrived and waits for the others).
  std::optional<EscapeStep> update(const Observation& obs, const ControllerContext& ctx);
  bool escaping() const { return escaping_; }
  int side() const { return side_; }
  bool following() const { return following_; }

 private:
  struct Sample {
    double t_s, along_m, across_m;
  };
  // Not escaping (any more); the progress window starts again at `now`.
  void end(const Sample& now);
  // Within a body and the speed cap's margin, across u_ref, of where this escape met a pocket's
  // dead end.
  bool in_dead_end_lane(double across_m, const ControllerContext& ctx) const;
  struct Opening {
    double seen_s, across_m;  // when and where across u_ref the way ahead was last clear
  };
  std::deque<Sample> history_;  // the last stall_window_s, oldest first
  bool escaping_ = false;
  int side_ = 1;
  // Before the stall: the furthest point along u_ref the robot had reached.
  double best_along_m_ = -std::numeric_limits<double>::infinity();
  std::optional<Opening> opening_;
  int dead_ends_ = 0;       // in this escape
  bool following_ = false;  // the pocket phase
  Vec3 heading_ = Vec3::Zero();  // while following: the direction it went last
  std::vector<double> dead_end_lanes_;  // across u_ref, where this escape met an enclosed dead end
};

}  // namespace erc::agent
