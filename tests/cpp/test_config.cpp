#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "bevplan/config.hpp"
#include "bevplan/errors.hpp"

using bevplan::InvalidConfig;
using bevplan::PlannerConfig;

TEST(PlannerConfig, DefaultsAreThePapers) {
  const PlannerConfig c;
  EXPECT_EQ(c.profile, bevplan::Profile::Paper);
  EXPECT_EQ(c.alpha, 1.0);
  EXPECT_EQ(c.eps, 1.0);
  EXPECT_EQ(c.steer_weight, 0.5);
  EXPECT_EQ(c.max_steer_diff_deg, 45.0);
  EXPECT_NO_THROW(c.validate());
}

TEST(PlannerConfig, RejectsEachBadValueByName) {
  const double nan = std::nan(""), inf = std::numeric_limits<double>::infinity();
  struct Case {
    const char* name;
    void (*apply)(PlannerConfig&, double);
    double value;
  };
  const Case cases[] = {
      {"alpha", [](PlannerConfig& c, double v) { c.alpha = v; }, nan},
      {"alpha", [](PlannerConfig& c, double v) { c.alpha = v; }, -1.0},
      {"eps", [](PlannerConfig& c, double v) { c.eps = v; }, 0.0},
      {"eps", [](PlannerConfig& c, double v) { c.eps = v; }, inf},
      {"steer_weight", [](PlannerConfig& c, double v) { c.steer_weight = v; }, -0.1},
      {"max_steer_diff_deg", [](PlannerConfig& c, double v) { c.max_steer_diff_deg = v; }, 200.0},
      {"goal_tolerance", [](PlannerConfig& c, double v) { c.goal_tolerance = v; }, nan},
      {"max_planning_time", [](PlannerConfig& c, double v) { c.max_planning_time = v; }, 0.0},
      {"max_planning_time", [](PlannerConfig& c, double v) { c.max_planning_time = v; }, inf},
      {"max_expansions",
       [](PlannerConfig& c, double v) { c.max_expansions = static_cast<std::int64_t>(v); }, -5},
      {"search_threads", [](PlannerConfig& c, double v) { c.search_threads = static_cast<int>(v); },
       0},
      {"search_threads", [](PlannerConfig& c, double v) { c.search_threads = static_cast<int>(v); },
       3},
  };
  for (const auto& bad : cases) {
    PlannerConfig c;
    bad.apply(c, bad.value);
    try {
      c.validate();
      ADD_FAILURE() << bad.name << " = " << bad.value << " was accepted";
    } catch (const InvalidConfig& e) {
      EXPECT_NE(std::string(e.what()).find(bad.name), std::string::npos) << e.what();
      EXPECT_EQ(e.code(), bevplan::ErrorCode::InvalidConfig);
    }
  }
}

TEST(PlannerConfig, ProfileNames) {
  EXPECT_EQ(bevplan::profile_from_string("astar"), bevplan::Profile::AStar);
  EXPECT_EQ(bevplan::profile_from_string("paper"), bevplan::Profile::Paper);
  EXPECT_THROW(bevplan::profile_from_string("dijkstra"), InvalidConfig);
  EXPECT_STREQ(bevplan::to_string(bevplan::Profile::AStar), "astar");
}

TEST(Errors, EachKindHasItsCodeAndName) {
  const bevplan::InvalidArray bad_shape("poses must be an N x 3 array");
  const bevplan::InvalidInput& as_family = bad_shape;
  EXPECT_EQ(as_family.code(), bevplan::ErrorCode::InvalidArray);
  EXPECT_STREQ(bevplan::to_string(bevplan::ErrorCode::InvalidArray), "InvalidArray");
  EXPECT_STREQ(bevplan::to_string(bevplan::ErrorCode::InvalidMap), "InvalidMap");
}
