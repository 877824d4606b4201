#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <thread>

#include "bevplan/bevplan.hpp"
#include "grid_fixtures.hpp"

using namespace bevplan;
using bevplan::test::TextMap;

namespace {
/// The factor on this suite's time allowances: instrumented runs (the sanitizers, valgrind) are
/// slower (the sanitizers about 3 times, valgrind 50), and `make sanitize` says by how much in
/// BEVPLAN_TIME_SCALE.
double time_scale() {
  const char* v = std::getenv("BEVPLAN_TIME_SCALE");
  return v != nullptr ? std::max(1.0, std::strtod(v, nullptr)) : 1.0;
}
const TextMap kRoom({"..........", "..........", "...####...", "...#......", "...#......",
                     ".........."});
}  // namespace

TEST(Planner, PointsAreCellCentresInMetres) {
  PlannerConfig config;
  config.profile = Profile::AStar;
  const Planner planner(kRoom.view(0.5), config);
  const PlanResult result = planner.plan({0, 0}, {5, 9});
  ASSERT_TRUE(result.ok());
  ASSERT_EQ(result.cells.rows(), result.points.rows());
  for (Eigen::Index i = 0; i < result.cells.rows(); ++i) {
    EXPECT_DOUBLE_EQ(result.points(i, 0), result.cells(i, 1) * 0.5);
    EXPECT_DOUBLE_EQ(result.points(i, 1), result.cells(i, 0) * 0.5);
  }
  EXPECT_EQ(result.cells(0, 0), 0);
  EXPECT_EQ(result.cells(result.cells.rows() - 1, 1), 9);
  EXPECT_GT(result.expansions, 0);
}

TEST(Planner, BadEndpointsThrowTypedErrors) {
  const Planner planner(kRoom.view());
  EXPECT_THROW(planner.plan({-1, 0}, {5, 9}), OutOfBounds);
  EXPECT_THROW(planner.plan({0, 0}, {6, 0}), OutOfBounds);
  EXPECT_THROW(planner.plan({0, 0}, {0, 10}), OutOfBounds);
  EXPECT_THROW(planner.plan({2, 3}, {5, 9}), Occupied);
  try {
    planner.plan({0, 0}, {3, 3});
    FAIL() << "goal on an obstacle was accepted";
  } catch (const Occupied& e) {
    EXPECT_NE(std::string(e.what()).find("goal (3, 3)"), std::string::npos) << e.what();
  }
}

TEST(Planner, BadConfigThrowsOnConstruction) {
  PlannerConfig config;
  config.alpha = std::nan("");
  EXPECT_THROW(Planner(kRoom.view(), config), InvalidConfig);
}

TEST(Planner, ManyQueriesReuseTheField) {
  const Planner planner(kRoom.view());
  const auto a = planner.plan({0, 0}, {5, 9});
  const auto b = planner.plan({5, 0}, {0, 9});
  const auto c = planner.plan({0, 0}, {5, 9});
  ASSERT_TRUE(a.ok() && b.ok() && c.ok());
  EXPECT_EQ(a.cost, c.cost);
  EXPECT_EQ(a.cells, c.cells);
}

TEST(Planner, ThreadsGiveTheSerialResults) {
  const Planner shared(kRoom.view());
  const auto serial = shared.plan({0, 0}, {5, 9});
  std::vector<PlanResult> results(4);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      if (t % 2 == 0) {
        results[t] = shared.plan({0, 0}, {5, 9});  // one planner shared by threads
      } else {
        const Planner own(kRoom.view());  // one planner per thread
        results[t] = own.plan({0, 0}, {5, 9});
      }
    });
  for (auto& th : threads) th.join();
  for (const auto& r : results) {
    EXPECT_EQ(r.cost, serial.cost);
    EXPECT_EQ(r.cells, serial.cells);
  }
}

TEST(Planner, TimeoutWithinBudget) {
  std::vector<std::uint8_t> open(400 * 400, 0);
  for (int r = 0; r < 400; ++r) open[r * 400 + 300] = 1;  // a wall: the goal side is unreachable
  PlannerConfig config;
  config.max_planning_time = 0.001;
  const Planner planner(GridView(open, 400, 400, 0.1), config);
  const auto result = planner.plan({0, 0}, {399, 399});
  EXPECT_EQ(result.status, Status::Timeout);
  EXPECT_NE(result.message.find("max_planning_time"), std::string::npos);
}

namespace {

/// A serpentine maze: walls every 6 rows, open at alternate ends. The path from top to bottom
/// runs the whole maze, which takes the paper search far longer than the tests wait.
std::vector<std::uint8_t> serpentine(int side) {
  std::vector<std::uint8_t> cells(static_cast<std::size_t>(side) * side, 0);
  for (int r = 5, k = 0; r < side - 1; r += 6, ++k)
    for (int c = 0; c < side; ++c)
      if (k % 2 == 0 ? c < side - 5 : c >= 5) cells[static_cast<std::size_t>(r) * side + c] = 1;
  return cells;
}

}  // namespace

TEST(Planner, CancelFromAnotherThreadStopsTheQueryAtOnce) {
  const int side = 1200;
  const std::vector<std::uint8_t> cells = serpentine(side);
  PlannerConfig config;
  config.max_planning_time = 60.0;
  const Planner planner(GridView(cells, side, side, 0.1), config);
  PlanResult result;
  const auto t0 = std::chrono::steady_clock::now();
  std::atomic<bool> calling{false};
  std::thread worker([&] {
    calling = true;
    // Plan after plan (each about half a second here), so that the cancel meets one running
    // however fast the search gets, under a sanitizer's time scale too.
    for (int plans = 0; plans < 1000; ++plans) {
      result = planner.plan({0, 0}, {side - 1, side - 1});
      if (result.status != Status::Success) break;
    }
  });
  // A cancel before the query begins does not reach it. The thread is waited for first, so that
  // a slow start on a loaded machine is not mistaken for the query's; then long enough for the
  // call to have read the cancel epoch, its first step.
  while (!calling) std::this_thread::yield();
  std::this_thread::sleep_for(std::chrono::duration<double>(0.1 * time_scale()));
  const auto cancelled_at = std::chrono::steady_clock::now();
  planner.cancel();
  worker.join();
  const double after =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - cancelled_at).count();
  EXPECT_EQ(result.status, Status::Cancelled) << result.message;
  EXPECT_NE(result.message.find("cancel"), std::string::npos);
  EXPECT_LT(after, 0.1 * time_scale());
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
            5.0 * time_scale());
  // A later query is not affected.
  EXPECT_EQ(planner.plan({0, 0}, {2, 7}).status, Status::Success);
}

TEST(Planner, AQueryMayBringItsOwnBudget) {
  const Planner planner(kRoom.view());  // the configured budget: 5 s
  // At 0 the search stops at its first look at the clock, before any expansion.
  const PlanResult none = planner.plan({0, 0}, {5, 9}, 0.0);
  EXPECT_EQ(none.status, Status::Timeout);
  EXPECT_EQ(none.message, "max_planning_time reached after 0 expansions");
  EXPECT_EQ(none.expansions, 0);
  EXPECT_EQ(planner.plan_pose({0.0, 0.0, 0.0}, Pose{0.9, 0.5, 0.0}, 0.0).status, Status::Timeout);
  EXPECT_EQ(planner.plan({0, 0}, {5, 9}, 1.0).status, Status::Success);
  EXPECT_EQ(planner.plan({0, 0}, {5, 9}).status, Status::Success);
  for (const double bad : {-1.0, std::nan(""), HUGE_VAL})
    EXPECT_THROW(planner.plan({0, 0}, {5, 9}, bad), InvalidConfig) << bad;

  std::vector<std::uint8_t> yard(200 * 200, 0);  // 40 m x 40 m at 0.2 m
  PlannerConfig truck;
  truck.profile = Profile::Kinematic;
  const Planner kinematic(GridView(yard, 200, 200, 0.2), truck);
  const PlanResult cut = kinematic.plan_pose({10, 20, 0}, Pose{30, 20, 0}, 0.0);
  EXPECT_EQ(cut.status, Status::Timeout) << cut.message;
  EXPECT_EQ(kinematic.plan_pose({10, 20, 0}, Pose{30, 20, 0}).status, Status::Success);
}

TEST(Planner, AHugeBudgetIsNoLimit) {
  PlannerConfig config;
  config.max_planning_time = 1e12;  // its nanoseconds overflow the clock: treated as no limit
  const Planner planner(kRoom.view(), config);
  EXPECT_EQ(planner.plan({0, 0}, {5, 9}).status, Status::Success);
}

TEST(Planner, ThePlannerKeepsItsOwnCopyOfTheMap) {
  std::vector<std::uint8_t> cells(20 * 20, 0);
  const Planner planner(GridView(cells, 20, 20, 0.1));
  for (int r = 0; r < 20; ++r) cells[r * 20 + 10] = 1;  // a wall added after construction
  const PlanResult result = planner.plan({5, 0}, {5, 19});
  ASSERT_TRUE(result.ok());
  EXPECT_EQ(result.cells.rows(), 20);  // straight through, as the map was
  EXPECT_FALSE(planner.grid().occupied(5, 10));
}

TEST(Planner, AnExhaustedKinematicSearchTriesOnceMoreWithShorterPrimitives) {
  // A corridor closed at its east end: forward only, the truck cannot turn round to the goal
  // behind it, so both passes expand everything they reach.
  const int rows = 150, cols = 400;  // 80 m x 30 m at 0.2 m
  std::vector<std::uint8_t> cells(static_cast<std::size_t>(rows) * cols, 0);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c)
      if (r <= 50 || r >= 100 || c >= 350) cells[static_cast<std::size_t>(r) * cols + c] = 1;
  PlannerConfig config;
  config.profile = Profile::Kinematic;
  const Planner planner(GridView(cells, rows, cols, 0.2), config);
  const PlanResult stuck = planner.plan_pose({40.0, 15.0, 0.0}, Pose{15.0, 15.0, 0.0});
  EXPECT_EQ(stuck.status, Status::NoPath);
  EXPECT_NE(stuck.message.find("primitives of 0.53 m"), std::string::npos) << stuck.message;
  EXPECT_NE(stuck.message.find("a first pass with primitives of 1.06 m"), std::string::npos);
  // A finer pass stopped by a limit is a timeout: it might have found a path the first pass's
  // bins pruned. The message says what each pass did.
  PlannerConfig one_pass = config;
  one_pass.kinematic.step_length = planner.kinematic_settings().step;
  const std::int64_t first = Planner(GridView(cells, rows, cols, 0.2), one_pass)
                                 .plan_pose({40.0, 15.0, 0.0}, Pose{15.0, 15.0, 0.0})
                                 .expansions;
  PlannerConfig limited = config;
  limited.max_expansions = first + 5;
  const PlanResult cut = Planner(GridView(cells, rows, cols, 0.2), limited)
                             .plan_pose({40.0, 15.0, 0.0}, Pose{15.0, 15.0, 0.0});
  EXPECT_EQ(cut.status, Status::Timeout);
  EXPECT_EQ(cut.expansions, first + 5);
  EXPECT_EQ(cut.message,
            "max_expansions reached: a first pass with primitives of 1.06 m expanded "
            "every bin it reached (" +
                std::to_string(first) +
                " expansions) without reaching the goal, and a finer pass with "
                "primitives of 0.53 m had expanded 5");
  // A first pass that uses up max_expansions leaves nothing to a finer one: a timeout too.
  limited.max_expansions = first;
  const PlanResult spent = Planner(GridView(cells, rows, cols, 0.2), limited)
                               .plan_pose({40.0, 15.0, 0.0}, Pose{15.0, 15.0, 0.0});
  EXPECT_EQ(spent.status, Status::Timeout);
  EXPECT_EQ(spent.expansions, first);
  EXPECT_NE(spent.message.find("leaving none for a finer pass"), std::string::npos)
      << spent.message;
  // A primitive length that was set is kept: one pass.
  config.kinematic.step_length = 1.0;
  const Planner set(GridView(cells, rows, cols, 0.2), config);
  const PlanResult once = set.plan_pose({40.0, 15.0, 0.0}, Pose{15.0, 15.0, 0.0});
  EXPECT_EQ(once.status, Status::NoPath);
  EXPECT_EQ(once.message.find("first pass"), std::string::npos);
}

TEST(Planner, RefusesWhatAQueryCannotMean) {
  std::vector<std::uint8_t> yard(200 * 200, 0);  // 40 m x 40 m at 0.2 m
  PlannerConfig truck;
  truck.profile = Profile::Kinematic;
  const Planner kinematic(GridView(yard, 200, 200, 0.2), truck);
  Goal far(Pose{30, 20, 0});
  far.approach_length = 1e10;  // longer than the map: refused before any work sized by it
  EXPECT_THROW(kinematic.plan_pose({10, 20, 0}, far, 0.01), InvalidConfig);
  EXPECT_THROW(kinematic.plan_pose({10, 20, 1e16}, Pose{30, 20, 0}), OutOfBounds);
  EXPECT_THROW(kinematic.plan_pose({10, 20, 0}, Pose{30, 20, -1e300}), OutOfBounds);

  const Planner grid(kRoom.view());
  Goal tolerant(Pose{0.9, 0.5, 0.0});
  tolerant.position_tolerance = 0.5;  // the grid profiles end within goal_tolerance cells
  EXPECT_THROW(grid.plan_pose({0.0, 0.0, 0.0}, tolerant), InvalidConfig);
}
