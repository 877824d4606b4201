#include <gtest/gtest.h>

#include <thread>

#include "bevplan/bevplan.hpp"
#include "grid_fixtures.hpp"

using namespace bevplan;
using bevplan::test::TextMap;

namespace {
const TextMap kRoom({"..........",
                     "..........",
                     "...####...",
                     "...#......",
                     "...#......",
                     ".........."});
}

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
  const Planner planner(GridView(open.data(), 400, 400, 0.1), config);
  const auto result = planner.plan({0, 0}, {399, 399});
  EXPECT_EQ(result.status, Status::Timeout);
  EXPECT_NE(result.message.find("max_planning_time"), std::string::npos);
}
