#include <gtest/gtest.h>

#include <cmath>

#include "bevplan/bevplan.hpp"
#include "kinematic_search.hpp"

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
        if (col * r >= x0 && col * r <= x1 && row * r >= y0 && row * r <= y1)
          cells[row * cols + col] = 1;
  }
  GridView view() const { return GridView(cells, rows, cols, r); }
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
    const double ds =
        std::hypot(r.poses(i, 0) - r.poses(i - 1, 0), r.poses(i, 1) - r.poses(i - 1, 1));
    EXPECT_LE(ds, 0.1 + 1e-9);
    // A chord ds of a circle of radius R turns the heading by 2 asin(ds / 2R).
    EXPECT_LE(std::abs(wrap(r.poses(i, 2) - r.poses(i - 1, 2))),
              2 * std::asin(std::min(1.0, ds * kmax / 2)) + 1e-9);
  }
  const Eigen::Index last = r.poses.rows() - 1;
  const auto& k = planner.config().kinematic;
  EXPECT_LE(std::hypot(r.poses(last, 0) - goal.x, r.poses(last, 1) - goal.y),
            k.goal_position_tolerance);
  EXPECT_LE(std::abs(wrap(r.poses(last, 2) - goal.yaw)), k.goal_heading_tolerance_deg * M_PI / 180);
}

}  // namespace

TEST(KinematicSearch, PrimitiveTurnsOneHeadingBinAtFullLock) {
  const PlannerConfig c = kinematic();
  const double step = primitive_length(c, 0.1);
  EXPECT_NEAR(step / planning_radius(c), 2 * M_PI / c.kinematic.heading_bins, 1e-12);
  EXPECT_NEAR(planning_radius(c), c.vehicle.min_turning_radius() / c.kinematic.steer_fraction,
              1e-12);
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
  Map map(250, 500, 0.2);     // 100 m x 50 m
  map.block(35, 10, 45, 32);  // a rock across the direct line
  const Planner planner(map.view(), kinematic());
  const Pose start{8, 20, 0}, goal{85, 38, 0};
  const PlanResult r = planner.plan_pose(start, goal);
  expect_drivable(planner, r, goal);
  EXPECT_GT(r.expansions, 1);
}

TEST(KinematicSearch, NoPathWithShortPrimitivesSaysWhyAndWhatStepMovesOn) {
  Map map(250, 500, 0.2);  // the rock before the offset lane, as above
  map.block(35, 10, 45, 32);
  const Pose start{8, 20, 0}, goal{85, 38, 0};
  // On one lattice everywhere: in the open the primitives would double until they move on.
  const auto plan_with = [&](double step, int heading_bins, int open_space_levels = 0) {
    PlannerConfig c = kinematic();
    c.kinematic.step_length = step;
    c.kinematic.heading_bins = heading_bins;
    c.kinematic.open_space_levels = open_space_levels;
    return Planner(map.view(), c).plan_pose(start, goal);
  };
  // 0.1 m stays within a 0.2 m bin's diagonal and turns 0.1 / 12.16 rad, 0.09 of a 5° bin.
  const PlanResult both = plan_with(0.1, 72);
  ASSERT_EQ(both.status, Status::NoPath);
  EXPECT_NE(both.message.find(". Its primitives of 0.10 m are shorter than a 0.20 m bin's "
                              "diagonal, so a move can end in the bin it left, and turn only "
                              "0.09 of a heading bin at the planning turn"),
            std::string::npos)
      << both.message;
  EXPECT_NE(both.message.find("a step_length of at least 0.53 m lets the search move on"),
            std::string::npos)
      << both.message;
  EXPECT_EQ(plan_with(0.53, 72).status, Status::Success);
  // At 600 headings 0.1 m turns 0.79 of a bin: only the bin's diagonal holds it back.
  const PlanResult stays = plan_with(0.1, 600);
  ASSERT_EQ(stays.status, Status::NoPath);
  EXPECT_NE(stays.message.find("can end in the bin it left: a step_length of at least 0.28 m"),
            std::string::npos)
      << stays.message;
  EXPECT_EQ(stays.message.find("heading bin at"), std::string::npos) << stays.message;
  EXPECT_EQ(plan_with(0.29, 600).status, Status::Success);
  // Doubled twice where the truck is clear of the rock by 0.4 m, 0.1 m primitives move on.
  EXPECT_EQ(plan_with(0.1, 600, 2).status, Status::Success);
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
  const PlanResult stuck = forward_only.plan_pose(start, goal);
  EXPECT_NE(stuck.status, Status::Success);
  EXPECT_EQ(stuck.message.find("Its primitives"), std::string::npos) << stuck.message;
  PlannerConfig both = forward;
  both.kinematic.allow_reverse = true;
  const Planner with_reverse(map.view(), both);
  const PlanResult r = with_reverse.plan_pose(start, goal);
  expect_drivable(with_reverse, r, goal);
  EXPECT_TRUE((r.directions.array() == -1).any());
}

TEST(KinematicSearch, KeepsTheSameNodesOnCraftedMaps) {
  // The search's own expansions and costs on two crafted maps, pinned: round a rock, and a dead
  // end that forward motion alone cannot leave, where both passes expand every bin they reach.
  // The order in which a primitive's tests run and the motion checks' shortcuts are there for
  // speed only; a change to them that kept or dropped another node would show here.
  PlannerConfig config = kinematic();
  config.max_planning_time = 600.0;  // both end by themselves, however slow the machine (valgrind)
  Map rock(250, 500, 0.2);
  rock.block(35, 10, 45, 32);
  const PlanResult around = Planner(rock.view(), config).plan_pose({8, 20, 0}, {85, 38, 0});
  ASSERT_EQ(around.status, Status::Success) << around.message;
  EXPECT_EQ(around.expansions, 11);
  EXPECT_NEAR(around.cost, 109.306644455154, 1e-9);

  Map dead_end(150, 400, 0.2);
  dead_end.block(0, 0, 80, 10);
  dead_end.block(0, 20, 80, 30);
  dead_end.block(70, 0, 80, 30);
  const PlanResult stuck = Planner(dead_end.view(), config).plan_pose({40, 15, 0}, {15, 15, 0});
  EXPECT_EQ(stuck.status, Status::NoPath) << stuck.message;
  EXPECT_EQ(stuck.expansions, 2214);
}

namespace {

/// A car parked in a parallel slot along x: rear axle at (12, 20), a curb 0.15 m beside it, and
/// the cars behind and ahead `end_room` metres from its bumpers, level with it.
Map parking_slot(const VehicleConfig& car, double end_room) {
  Map map(300, 300, 0.1);
  const double rear = 12.0 - car.rear_overhang - end_room;
  const double front = 12.0 + car.length - car.rear_overhang + end_room;
  const double side = 20.0 - car.width / 2, curb = 20.0 + car.width / 2 + 0.15;
  map.block(rear - 2.0, curb, front + 2.0, curb + 0.3);
  map.block(rear - 2.0, side, rear, curb);
  map.block(front, side, front + 2.0, curb);
  return map;
}

}  // namespace

namespace {

/// The TPCAP competition's car, reversing allowed, 5 cm of margin: what parks in the slots.
PlannerConfig parking_car() {
  PlannerConfig config = kinematic();
  config.vehicle.length = 4.689;
  config.vehicle.width = 1.942;
  config.vehicle.wheelbase = 2.8;
  config.vehicle.rear_overhang = 0.929;
  config.vehicle.max_steer_deg = 0.7 * 180.0 / M_PI;
  config.kinematic.allow_reverse = true;
  config.kinematic.footprint_margin = 0.05;
  return config;
}

}  // namespace

TEST(KinematicSearch, ParksExactlyInASlotWithSixtyCentimetresToSpareAtEachEnd) {
  // 0.6 m beyond each bumper: leaving the slot takes several short runs a few centimetres
  // apart, which the coarse bins merge; the tree sealed in at the slot starts again on the fine
  // lattice (without it, the search found nothing here in 10 s).
  PlannerConfig config = parking_car();
  config.max_planning_time = 60.0;  // 0.02 s here; room for valgrind
  const Map slot = parking_slot(config.vehicle, 0.6);
  const Planner planner(slot.view(), config);
  Goal parked(Pose{12, 20, 0});
  parked.position_tolerance = 0.05;
  const PlanResult r = planner.plan_pose({18, 16, 0}, parked);
  ASSERT_EQ(r.status, Status::Success) << r.message;
  const auto& fp = planner.footprint();
  for (Eigen::Index i = 1; i < r.poses.rows(); ++i)  // the continuous motion, between samples too
    ASSERT_FALSE(fp.motion_collides({r.poses(i - 1, 0), r.poses(i - 1, 1), r.poses(i - 1, 2)},
                                    {r.poses(i, 0), r.poses(i, 1), r.poses(i, 2)}))
        << "motion into sample " << i;
  const Eigen::Index last = r.poses.rows() - 1;
  EXPECT_LE(std::hypot(r.poses(last, 0) - 12.0, r.poses(last, 1) - 20.0), 0.05);
  EXPECT_TRUE((r.directions.array() == -1).any());
  EXPECT_EQ(r.expansions, 251);
}

TEST(KinematicSearch, AGoalSealedInOnEveryLatticeIsANoPathAtOnce) {
  // 0.15 m beyond each bumper: the car cannot leave the slot (benchmarks/slot_escape.py). The
  // tree from the goal runs out of bins on the coarse and the fine lattice, then again with
  // the finer pass's shorter primitives, and the query ends there, not when the budget does.
  PlannerConfig config = parking_car();
  config.max_planning_time = 60.0;
  const Map slot = parking_slot(config.vehicle, 0.15);
  const Planner planner(slot.view(), config);
  Goal parked(Pose{12, 20, 0});
  parked.position_tolerance = 0.05;
  const PlanResult r = planner.plan_pose({18, 16, 0}, parked);
  ASSERT_EQ(r.status, Status::NoPath) << r.message;
  EXPECT_NE(r.message.find("the goal is sealed in under these limits"), std::string::npos)
      << r.message;
  EXPECT_NE(r.message.find("so did a first pass"), std::string::npos) << r.message;
  EXPECT_LT(r.expansions, 5000);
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
  EXPECT_THROW(planner.plan_pose({1, 20, 0}, {30, 20, 0}), Occupied);   // rear leaves the map
  EXPECT_THROW(planner.plan_pose({10, 20, 0}, {51, 20, 0}), Occupied);  // goal on the wall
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

namespace {

/// A 60 m x 40 m yard at 0.2 m with a walled bay at its top (x 25-32.4 m, y 0-14 m).
Map yard() {
  Map map(200, 300, 0.2);
  map.block(0, 0, 60, 1.5);
  map.block(20, 0, 24.9, 14);
  map.block(32.5, 0, 37.4, 14);
  return map;
}

PlannerConfig truck_with_reverse() {
  PlannerConfig c = kinematic();
  c.kinematic.allow_reverse = true;
  return c;
}

}  // namespace

namespace {

/// PythonRobotics' Hybrid A* scene: 62 m square, walls from the bottom at x = 20 m and from the
/// top at x = 40 m.
Map python_robotics_yard() {
  Map map(620, 620, 0.1);
  map.block(0, 0, 62, 0.2);
  map.block(0, 61.7, 62, 62);
  map.block(0, 0, 0.2, 62);
  map.block(61.7, 0, 62, 62);
  map.block(20, 0, 20.2, 40);
  map.block(40, 20, 40.2, 62);
  return map;
}

/// Its car: 4.3 m long, a turning radius of 5.2 m, reverse allowed.
PlannerConfig python_robotics_car() {
  PlannerConfig config = kinematic();
  config.max_planning_time = 60.0;
  config.vehicle.length = 4.3;
  config.vehicle.width = 2.0;
  config.vehicle.wheelbase = 3.0;
  config.vehicle.rear_overhang = 1.0;
  config.vehicle.max_steer_deg = std::atan(3.0 / 5.2) * 180.0 / M_PI;
  config.kinematic.allow_reverse = true;
  return config;
}

}  // namespace

TEST(KinematicSearch, ACarCrossesAnOpenYardRoundTwoWallsInFewExpansions) {
  // Start and goal 57 m apart facing opposite ways. On one lattice of 0.27 m bins and 0.53 m
  // primitives, without joining the trees, it took 114,394 expansions: each tree flooded the
  // near side of a wall whose end the car must swing wide round.
  const Map map = python_robotics_yard();
  const Planner planner(map.view(), python_robotics_car());
  const Pose goal{50, 50, -M_PI / 2};
  const PlanResult r = planner.plan_pose({10, 10, M_PI / 2}, goal);
  expect_drivable(planner, r, goal);
  const auto& fp = planner.footprint();
  for (Eigen::Index i = 1; i < r.poses.rows(); ++i)  // the continuous motion, between samples too
    ASSERT_FALSE(fp.motion_collides({r.poses(i - 1, 0), r.poses(i - 1, 1), r.poses(i - 1, 2)},
                                    {r.poses(i, 0), r.poses(i, 1), r.poses(i, 2)}))
        << "motion into sample " << i;
  EXPECT_LT(r.expansions, 5000);
}

TEST(KinematicSearch, AReusedPlannerAnswersAsAFreshOne) {
  // The trees' buffers are kept from query to query: what a long search left in them must not
  // show in the next answer.
  const Map map = python_robotics_yard();
  const Planner reused(map.view(), python_robotics_car());
  ASSERT_EQ(reused.plan_pose({10, 10, M_PI / 2}, Pose{50, 50, -M_PI / 2}).status, Status::Success);
  const Pose start{30, 10, 0}, goal{30, 50, M_PI};
  const PlanResult again = reused.plan_pose(start, goal);
  const PlanResult fresh = Planner(map.view(), python_robotics_car()).plan_pose(start, goal);
  ASSERT_EQ(again.status, Status::Success) << again.message;
  EXPECT_EQ(again.expansions, fresh.expansions);
  EXPECT_EQ(again.cost, fresh.cost);
  EXPECT_TRUE(again.poses == fresh.poses);
}

TEST(KinematicSearch, ReverseApproachEndsStraightAndExactlyOnTheSpot) {
  const Map map = yard();
  const Planner planner(map.view(), truck_with_reverse());
  Goal goal(Pose{28.7, 7.0, M_PI / 2});  // facing out of the bay, rear towards its wall
  goal.position_tolerance = 0.01;
  goal.heading_tolerance_deg = 0.1;
  goal.approach_length = 9.0;
  goal.approach_direction = -1;
  const PlanResult r = planner.plan_pose({10, 30, 0}, goal);
  expect_drivable(planner, r, goal.pose);
  const Eigen::Index last = r.poses.rows() - 1;
  EXPECT_LE(std::hypot(r.poses(last, 0) - 28.7, r.poses(last, 1) - 7.0), 0.01);
  EXPECT_LE(std::abs(wrap(r.poses(last, 2) - M_PI / 2)), 0.1 * M_PI / 180);
  // The last 9 m: reverse, straight, on the goal's axis.
  double driven = 0.0;
  for (Eigen::Index i = last; i > 0 && driven < 9.0 - 1e-9; --i) {
    driven += std::hypot(r.poses(i, 0) - r.poses(i - 1, 0), r.poses(i, 1) - r.poses(i - 1, 1));
    EXPECT_EQ(r.directions(i), -1);
    EXPECT_EQ(r.curvatures(i), 0.0);
    EXPECT_NEAR(r.poses(i - 1, 0), 28.7, 1e-6);
  }
  EXPECT_NEAR(driven, 9.0, 1e-6);
  EXPECT_TRUE((r.directions.array() == 1).any());  // it came in forward first
}

TEST(KinematicSearch, BlockedApproachIsNoPathSayingSo) {
  Map map = yard();
  map.block(28, 17.5, 29, 18);  // a boulder in the bay's mouth, on the approach only
  const Planner planner(map.view(), truck_with_reverse());
  Goal goal(Pose{28.7, 7.0, M_PI / 2});
  goal.approach_length = 9.0;
  goal.approach_direction = -1;
  const PlanResult r = planner.plan_pose({10, 30, 0}, goal);
  EXPECT_EQ(r.status, Status::NoPath);
  EXPECT_NE(r.message.find("approach"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("blocked"), std::string::npos) << r.message;
}

TEST(KinematicSearch, BadGoalSettingsThrowNamingTheField) {
  const Map map = yard();
  const Planner planner(map.view(), truck_with_reverse());
  Goal goal(Pose{28.7, 7.0, M_PI / 2});
  goal.approach_direction = 0;
  EXPECT_THROW(planner.plan_pose({10, 30, 0}, goal), InvalidConfig);
  goal.approach_direction = 1;
  goal.position_tolerance = -0.1;
  try {
    planner.plan_pose({10, 30, 0}, goal);
    FAIL() << "no error";
  } catch (const InvalidConfig& e) {
    EXPECT_NE(std::string(e.what()).find("goal.position_tolerance"), std::string::npos);
  }
}

TEST(KinematicSearch, BothSearchesConnectFromATightStartToo) {
  // The truck starts deep in the bay facing into it and must come out in reverse: the search
  // back from the open goal and the one from the start meet either way.
  const Map map = yard();
  const Planner planner(map.view(), truck_with_reverse());
  const Pose start{28.7, 10.5, -M_PI / 2};
  const PlanResult r = planner.plan_pose(start, Pose{45, 30, 0});
  expect_drivable(planner, r, Pose{45, 30, 0});
  EXPECT_EQ(r.directions(1), -1);  // it leaves in reverse
}

TEST(KinematicSearch, NoPathNamesTheLimitsItSearchedUnder) {
  Map map = yard();
  map.block(30, 0, 30.4, 40);  // a wall across the whole yard
  const Planner planner(map.view(), truck_with_reverse());
  const PlanResult r = planner.plan_pose({10, 30, 0}, Pose{50, 30, 0});
  EXPECT_EQ(r.status, Status::NoPath);
  EXPECT_EQ(r.message.find("exhaust"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("passage"), std::string::npos) << r.message;
}

TEST(KinematicSearch, SettingsFollowTheVehicle) {
  PlannerConfig c = truck_with_reverse();
  const KinematicSettings truck = derive_settings(c, 0.1);
  EXPECT_NEAR(truck.radius, c.vehicle.min_turning_radius() / 0.85, 1e-12);
  EXPECT_NEAR(truck.min_segment, truck.step, 1e-12);
  EXPECT_NEAR(truck.gear_penalty, c.vehicle.wheelbase, 1e-12);
  EXPECT_NEAR(truck.bin_size, 0.5 * truck.step, 1e-12);
  c.vehicle.wheelbase = 2.8;
  c.vehicle.length = 4.689;
  c.vehicle.width = 1.942;
  c.vehicle.rear_overhang = 0.929;
  c.vehicle.max_steer_deg = 0.7 * 180 / M_PI;
  const KinematicSettings car = derive_settings(c, 0.1);
  EXPECT_LT(car.radius, truck.radius / 2);
  EXPECT_LT(car.step, truck.step / 2);
  c.kinematic.min_segment_length = 2.5;
  c.kinematic.bin_size = 0.3;
  EXPECT_EQ(derive_settings(c, 0.1).min_segment, 2.5);
  EXPECT_EQ(derive_settings(c, 0.1).bin_size, 0.3);
  EXPECT_NE(car.describe().find("turning radius"), std::string::npos);
}
