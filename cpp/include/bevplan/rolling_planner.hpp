#pragma once
// The planner in the loop: called with every new BEV grid while the truck drives, it checks the
// trajectory ahead on that grid, replans and stitches without a jolt, and stops short of what
// it cannot pass, each call within a cycle budget.
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "bevplan/config.hpp"
#include "bevplan/goal.hpp"
#include "bevplan/grid_view.hpp"
#include "bevplan/speed_profile.hpp"
#include "bevplan/vehicle.hpp"

namespace bevplan {

namespace detail {
class RollingCycle;
}

/// The truck as the caller measures it: rear axle pose in the grid's frame (m, rad), speed
/// v >= 0 (m/s) in the gear `direction` (+1 forward, -1 reverse), wheel angle (rad, + left).
struct VehicleState {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
  double v = 0.0;
  double steering = 0.0;
  int direction = 1;

  Pose pose() const { return {x, y, yaw}; }
  /// Throws InvalidInput naming the first field that is not finite or out of range.
  void validate() const;
};

/// What one update did.
enum class RollingEvent {
  Kept,       ///< the current trajectory still holds on the new grid
  Replanned,  ///< a new trajectory, stitched onto the committed part of the old one
  Stopping,   ///< no valid plan this cycle: braking to rest short of what blocks the way
  Arrived,    ///< at the goal, at rest
  Failed,     ///< nothing to drive (no plan yet and none found); standing still
};

/// "Kept", "Replanned", ...
const char* to_string(RollingEvent event) noexcept;

/// A route from the fleet system: poses along the way (grid frame) and the final goal. Each
/// cycle the planner aims at the farthest free route pose inside the grid ahead of the truck,
/// and at the goal once that is inside.
struct Route {
  std::vector<Pose> poses;
  Goal goal;
};

struct RollingOptions {
  /// Seconds one update() may take, whatever the grid: set-up, check, search and timing.
  double cycle_budget = 0.1;
  /// A replan starts on the current trajectory where the truck will be this many seconds from
  /// now (at least cycle_budget; 0: twice cycle_budget), or at the next cusp if that comes
  /// first; what lies before it is kept as it is.
  double commit_time = 0.0;
  /// Off the trajectory by more than this (m), the truck is replanned from where it is.
  double off_track_distance = 1.0;
  /// Seconds between attempts to improve on a trajectory that still holds.
  double replan_period = 1.0;
  /// An improvement is adopted only when it reaches the goal this fraction sooner: two
  /// near-equal paths never alternate.
  double hysteresis = 0.1;
  /// How far ahead (m) the grid is sensed: the planned speed is capped so that the truck can
  /// always brake to rest within it. Infinity: no cap.
  double sensing_range = std::numeric_limits<double>::infinity();
  /// Consecutive updates a newly occupied cell must be seen before it counts (dust, rain, a
  /// flickering LiDAR). 1, the default, counts every cell at once. Above 1 a real obstacle is
  /// also acted on only that many cycles later: at 10 Hz and 4 m/s, 3 updates are 0.8 m less
  /// warning, which sensing_range must cover.
  int confirm_updates = 1;
  /// Distance (m) from a start inside footprint_margin (a new detection beside the truck)
  /// within which a plan may keep to a smaller margin, as long as the true body is clear.
  double start_release = 0.0;  ///< 0: the vehicle's length

  /// Throws InvalidConfig naming the first bad value.
  void validate() const;
};

struct RollingStep {
  RollingEvent event = RollingEvent::Failed;
  std::string reason;  ///< why, in words ("blocked 23.4 m ahead", "a path 14 % sooner", ...)
  /// What to drive from now on, its t on the caller's clock; its first sample is at or before
  /// `now`. Empty only when Failed.
  std::vector<TimedSample> trajectory;
  double planning_time = 0.0;  ///< seconds this update took
};

/// A planner for the loop. Not for several threads at once (each truck has its own); it
/// keeps no global state.
class RollingPlanner {
 public:
  RollingPlanner(const PlannerConfig& config, const Goal& goal, const RollingOptions& options = {});
  RollingPlanner(const PlannerConfig& config, const Route& route,
                 const RollingOptions& options = {});
  RollingPlanner(RollingPlanner&&) noexcept;
  RollingPlanner& operator=(RollingPlanner&&) noexcept;
  ~RollingPlanner();

  /// One cycle: `grid` is the latest BEV grid (borrowed for the call), `state` the truck's,
  /// `now` the caller's clock (s). Never throws for what the loop meets (a start inside the
  /// margin, a goal covered, no path): those are events; throws InvalidInput only for a state
  /// or a grid that is malformed.
  RollingStep update(const GridView& grid, const VehicleState& state, double now);
  /// The same for a grid that moves with the truck (a rolling window): its frame's origin lies
  /// at `origin` (x, y in metres; no rotation) in the frame of the state, the goal, the route
  /// and every trajectory.
  RollingStep update(const GridView& grid, const VehicleState& state, double now,
                     const Pose& origin);

  /// A new goal: the next update replans to it ("goal changed").
  void set_goal(const Goal& goal);
  void set_route(const Route& route);

  const PlannerConfig& config() const noexcept;
  const RollingOptions& options() const noexcept;

 private:
  friend class detail::RollingCycle;
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace bevplan
