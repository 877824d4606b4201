// The rolling planner over a few cycles of a grid that changes: the first plan, a trajectory
// kept while it holds, a rock on it replanned round (stitched with pose, speed and wheel angle
// continuous) or stopped short of, and a start inside the margin planned out of.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "bevplan/bevplan.hpp"

using namespace bevplan;

namespace {

constexpr double kResolution = 0.2;

/// The factor on the cycle budget for instrumented runs (the sanitizers, valgrind).
double time_scale() {
  const char* scale = std::getenv("BEVPLAN_TIME_SCALE");
  return scale != nullptr ? std::max(1.0, std::atof(scale)) : 1.0;
}

/// A cycle budget that leaves room for valgrind and the sanitizers: BEVPLAN_TIME_SCALE times
/// half a second.
RollingOptions loose_cycles() {
  RollingOptions options;
  options.cycle_budget = 0.5 * time_scale();
  options.commit_time = options.cycle_budget;
  options.replan_period = 1e6;
  return options;
}

/// An open yard, 80 m x 40 m, walled round.
struct Yard {
  int rows = 200;
  int cols = 400;
  std::vector<std::uint8_t> cells = std::vector<std::uint8_t>(200 * 400, 0);
  Yard() {
    for (int c = 0; c < cols; ++c) cells[c] = cells[(rows - 1) * cols + c] = 1;
    for (int r = 0; r < rows; ++r) cells[r * cols] = cells[r * cols + cols - 1] = 1;
  }
  /// A block of cells covering x0..x1, y0..y1 metres.
  void rock(double x0, double y0, double x1, double y1) {
    const int r1 = std::min(rows - 1, static_cast<int>(y1 / kResolution));
    const int c1 = std::min(cols - 1, static_cast<int>(x1 / kResolution));
    for (int r = static_cast<int>(y0 / kResolution); r <= r1; ++r)
      for (int c = static_cast<int>(x0 / kResolution); c <= c1; ++c) cells[r * cols + c] = 1;
  }
  GridView view() const { return GridView(cells, rows, cols, kResolution); }
};

PlannerConfig truck() {
  PlannerConfig config;
  config.profile = Profile::Kinematic;
  config.kinematic.allow_reverse = true;
  return config;
}

/// Where a perfect tracker has the truck at `t`: the trajectory's sample due then.
VehicleState on(const std::vector<TimedSample>& s, double t) {
  std::size_t i = 0;
  while (i + 1 < s.size() && s[i + 1].t <= t) ++i;
  return {s[i].pose.x, s[i].pose.y, s[i].pose.yaw, s[i].v, s[i].steering, s[i].direction};
}

bool collides(const GridView& grid, const PlannerConfig& config,
              const std::vector<TimedSample>& s) {
  const Planner check(grid, config);
  for (std::size_t i = 1; i < s.size(); ++i)
    if (check.footprint().motion_collides(s[i - 1].pose, s[i].pose)) return true;
  return false;
}

}  // namespace

TEST(RollingPlanner, KeepsAHoldingTrajectoryAndReplansRoundARockWithoutAJolt) {
  Yard yard;
  RollingPlanner rolling(truck(), Goal(Pose{70, 20, 0}), loose_cycles());
  const RollingStep first = rolling.update(yard.view(), {10, 20, 0, 0, 0, 1}, 0.0);
  ASSERT_EQ(first.event, RollingEvent::Replanned) << first.reason;
  EXPECT_EQ(first.reason, "first plan");
  ASSERT_FALSE(first.trajectory.empty());
  EXPECT_DOUBLE_EQ(first.trajectory.front().pose.x, 10.0);

  const RollingStep kept = rolling.update(yard.view(), on(first.trajectory, 2.0), 2.0);
  EXPECT_EQ(kept.event, RollingEvent::Kept) << kept.reason;
  EXPECT_LE(kept.trajectory.front().t, 2.0);

  yard.rock(40, 18, 42, 22);  // on the straight line to the goal
  const VehicleState moving = on(first.trajectory, 6.0);
  ASSERT_GT(moving.v, 1.0);
  const RollingStep round = rolling.update(yard.view(), moving, 6.0);
  // Instrumented runs commit their longer cycle's worth of the way, which may reach past the
  // room a detour needs: stopping short of the rock is their answer, in the same update.
  if (time_scale() == 1.0) ASSERT_EQ(round.event, RollingEvent::Replanned) << round.reason;
  ASSERT_NE(round.event, RollingEvent::Kept) << round.reason;
  EXPECT_EQ(round.reason.rfind("blocked ", 0), 0u) << round.reason;
  EXPECT_FALSE(collides(yard.view(), truck(), round.trajectory));
  // Stitched: the committed samples are the old ones, so pose, speed and wheel angle run on
  // without a jump, and each interval keeps the steering rate.
  const VehicleConfig& v = truck().vehicle;
  const double rate = v.max_steering_rate_deg * M_PI / 180.0;
  for (std::size_t i = 1; i < round.trajectory.size(); ++i) {
    const TimedSample& a = round.trajectory[i - 1];
    const TimedSample& b = round.trajectory[i];
    ASSERT_LE(std::hypot(b.pose.x - a.pose.x, b.pose.y - a.pose.y), 0.15) << i;
    ASSERT_GE(b.t, a.t) << i;
    ASSERT_LE(std::abs(b.steering - a.steering), rate * (b.t - a.t) + 1e-9) << i;
    ASSERT_LE(b.v - a.v, v.max_acceleration * (b.t - a.t) + 1e-6) << i;
    ASSERT_LE(a.v - b.v, v.max_deceleration * (b.t - a.t) + 1e-6) << i;
  }
}

TEST(RollingPlanner, StopsShortOfAWallAcrossTheWayAndNeverThrowsForIt) {
  Yard yard;
  RollingPlanner rolling(truck(), Goal(Pose{70, 20, 0}), loose_cycles());
  const RollingStep first = rolling.update(yard.view(), {10, 20, 0, 0, 0, 1}, 0.0);
  ASSERT_EQ(first.event, RollingEvent::Replanned) << first.reason;
  yard.rock(45, 0, 46, 40);  // a wall from side to side: no way on
  const VehicleState moving = on(first.trajectory, 6.0);
  const RollingStep stop = rolling.update(yard.view(), moving, 6.0);
  ASSERT_EQ(stop.event, RollingEvent::Stopping) << stop.reason;
  EXPECT_EQ(stop.reason.rfind("blocked ", 0), 0u) << stop.reason;
  EXPECT_DOUBLE_EQ(stop.trajectory.back().v, 0.0);
  EXPECT_FALSE(collides(yard.view(), truck(), stop.trajectory));
  for (std::size_t i = 1; i < stop.trajectory.size(); ++i) {  // braking within the limit
    const TimedSample& a = stop.trajectory[i - 1];
    const TimedSample& b = stop.trajectory[i];
    ASSERT_LE(a.v - b.v, truck().vehicle.max_deceleration * (b.t - a.t) + 1e-6) << i;
  }
  const RollingStep again = rolling.update(yard.view(), on(stop.trajectory, 30.0), 30.0);
  EXPECT_EQ(again.event, RollingEvent::Stopping) << again.reason;
}

TEST(RollingPlanner, PlansOutOfAStartInsideTheMargin) {
  Yard yard;
  PlannerConfig config = truck();
  config.kinematic.footprint_margin = 0.5;
  const RollingOptions options = loose_cycles();
  // A rock 0.3 m beside the body's left side: inside the margin, clear of the body.
  const double half_width = config.vehicle.width / 2;
  yard.rock(12, 20 + half_width + 0.3, 13, 20 + half_width + 1.0);
  RollingPlanner rolling(config, Goal(Pose{70, 20, 0}), options);
  const RollingStep step = rolling.update(yard.view(), {10, 20, 0, 0, 0, 1}, 0.0);
  EXPECT_EQ(step.event, RollingEvent::Replanned) << step.reason;
}
