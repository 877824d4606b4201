#include <gtest/gtest.h>

#include <cmath>

#include "bevplan/bevplan.hpp"
#include "bevplan/kinematic_search.hpp"

using namespace bevplan;

namespace {

struct Map {
  int rows, cols;
  double r;
  std::vector<std::uint8_t> cells;
  Map(int rows_, int cols_, double r_) : rows(rows_), cols(cols_), r(r_), cells(rows_ * cols_, 0) {}
  void block(double x0, double y0, double x1, double y1) {
    for (int row = 0; row < rows; ++row)
      for (int col = 0; col < cols; ++col)
        if (col * r >= x0 && col * r <= x1 && row * r >= y0 && row * r <= y1) cells[row * cols + col] = 1;
  }
  GridView view() const { return GridView(cells.data(), rows, cols, r); }
};

PlannerConfig kinematic() {
  PlannerConfig c;
  c.profile = Profile::Kinematic;
  return c;
}

double wrap(double a) { return std::remainder(a, 2 * M_PI); }

/// The checks the issue names: footprint free at every sample (<= 0.1 m apart), no turn tighter
/// than R, heading continuous, goal pose met.
void expect_drivable(const Planner& planner, const PlanResult& r, const Pose& goal) {
  ASSERT_EQ(r.status, Status::Success) << r.message;
  const auto& fp = planner.footprint();
  const double kmax = planner.config().vehicle.max_curvature();
  for (Eigen::Index i = 0; i < r.poses.rows(); ++i) {
    const Pose p{r.poses(i, 0), r.poses(i, 1), r.poses(i, 2)};
    ASSERT_FALSE(fp.collides(p)) << "sample " << i;
    if (i == 0) continue;
    const double ds = std::hypot(r.poses(i, 0) - r.poses(i - 1, 0), r.poses(i, 1) - r.poses(i - 1, 1));
    EXPECT_LE(ds, 0.1 + 1e-9);
    // A chord ds of a circle of radius R turns the heading by 2 asin(ds / 2R).
    EXPECT_LE(std::abs(wrap(r.poses(i, 2) - r.poses(i - 1, 2))),
              2 * std::asin(std::min(1.0, ds * kmax / 2)) + 1e-9);
  }
  const Eigen::Index last = r.poses.rows() - 1;
  const auto& k = planner.config().kinematic;
  EXPECT_LE(std::hypot(r.poses(last, 0) - goal.x, r.poses(last, 1) - goal.y), k.goal_position_tolerance);
  EXPECT_LE(std::abs(wrap(r.poses(last, 2) - goal.yaw)), k.goal_heading_tolerance_deg * M_PI / 180);
}

}  // namespace

TEST(KinematicSearch, PrimitiveTurnsOneHeadingBinAtFullLock) {
  const PlannerConfig c = kinematic();
  const double step = primitive_length(c, 0.1);
  EXPECT_NEAR(step / planning_radius(c), 2 * M_PI / c.kinematic.heading_bins, 1e-12);
  EXPECT_NEAR(planning_radius(c), c.vehicle.min_turning_radius() / c.kinematic.steer_fraction, 1e-12);
  EXPECT_GT(step, 0.1 * M_SQRT2);  // leaves the cell
}

TEST(KinematicSearch, OpenRoadStraightAhead) {
  const Map map(200, 400, 0.2);  // 80 m x 40 m
  const Planner planner(map.view(), kinematic());
  const Pose start{10, 20, 0}, goal{60, 20, 0};
  const PlanResult r = planner.plan_pose(start, goal);
  expect_drivable(planner, r, goal);
  EXPECT_TRUE((r.directions.array() == 1).all());
  EXPECT_TRUE(r.analytic);  // the straight shot reaches the goal pose exactly
  EXPECT_NEAR(r.poses(r.poses.rows() - 1, 0), 60.0, 1e-6);
}

TEST(KinematicSearch, AroundARockIntoAnOffsetLane) {
  Map map(250, 500, 0.2);  // 100 m x 50 m
  map.block(35, 10, 45, 32);  // a rock across the direct line
  const Planner planner(map.view(), kinematic());
  const Pose start{8, 20, 0}, goal{85, 38, 0};
  const PlanResult r = planner.plan_pose(start, goal);
  expect_drivable(planner, r, goal);
  EXPECT_GT(r.expansions, 1);
}

TEST(KinematicSearch, DeadEndNeedsReverse) {
  // A 10 m wide corridor closed at the far end: the truck cannot turn round in it.
  Map map(150, 400, 0.2);  // 80 m x 30 m
  map.block(0, 0, 80, 10);
  map.block(0, 20, 80, 30);
  map.block(70, 0, 80, 30);
  PlannerConfig forward = kinematic();
  forward.max_planning_time = 2.0;
  const Pose start{40, 15, 0}, goal{15, 15, 0};
  const Planner forward_only(map.view(), forward);
  EXPECT_NE(forward_only.plan_pose(start, goal).status, Status::Success);
  PlannerConfig both = forward;
  both.kinematic.allow_reverse = true;
  const Planner with_reverse(map.view(), both);
  const PlanResult r = with_reverse.plan_pose(start, goal);
  expect_drivable(with_reverse, r, goal);
  EXPECT_TRUE((r.directions.array() == -1).any());
}

TEST(KinematicSearch, EnclosedGoalIsNoPathAndBadPosesThrow) {
  Map map(200, 400, 0.2);
  map.block(50, 5, 52, 35);
  map.block(50, 5, 75, 7);
  map.block(50, 33, 75, 35);
  map.block(73, 5, 75, 35);
  const Planner planner(map.view(), kinematic());
  const PlanResult r = planner.plan_pose({10, 20, 0}, {62, 20, 0});
  EXPECT_EQ(r.status, Status::NoPath);
  EXPECT_FALSE(r.message.empty());
  EXPECT_THROW(planner.plan_pose({1, 20, 0}, {30, 20, 0}), Occupied);     // rear leaves the map
  EXPECT_THROW(planner.plan_pose({10, 20, 0}, {51, 20, 0}), Occupied);    // goal on the wall
  EXPECT_THROW(planner.plan_pose({10, 20, 0}, {500, 20, 0}), OutOfBounds);
  EXPECT_THROW(planner.plan({0, 0}, {1, 1}), InvalidConfig);  // cells are for the grid profiles
}

TEST(KinematicSearch, ExpansionBudgetGivesTimeout) {
  Map map(250, 500, 0.2);
  map.block(35, 10, 45, 32);
  PlannerConfig c = kinematic();
  c.max_expansions = 5;
  const Planner planner(map.view(), c);
  const PlanResult r = planner.plan_pose({8, 20, 0}, {85, 38, 0});
  EXPECT_EQ(r.status, Status::Timeout);
  EXPECT_EQ(r.expansions, 5);
}
