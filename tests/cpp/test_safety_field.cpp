#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <opencv2/core.hpp>
#include <random>
#include <vector>

#include "bevplan/errors.hpp"
#include "bevplan/safety_field.hpp"
#include "grid_fixtures.hpp"

using bevplan::GridView;
using bevplan::SafetyField;
using bevplan::test::TextMap;

TEST(SafetyField, DistanceIsEuclideanToNearestObstacleCentre) {
  const TextMap map({".....", ".....", "..#..", ".....", "....."});
  const SafetyField field(map.view(), 1.0, 1.0);
  EXPECT_FLOAT_EQ(field.distance_at(2, 2), 0.0f);
  EXPECT_FLOAT_EQ(field.distance_at(2, 3), 1.0f);
  EXPECT_FLOAT_EQ(field.distance_at(1, 1), std::sqrt(2.0f));
  EXPECT_FLOAT_EQ(field.distance_at(0, 1), std::sqrt(5.0f));
  EXPECT_FLOAT_EQ(field.distance_at(0, 0), std::sqrt(8.0f));
}

TEST(SafetyField, PotentialFollowsThePapersFormula) {
  const TextMap map({"....#"});
  const double alpha = 2.0, eps = 0.5, r = 0.1;
  const SafetyField field(map.view(r), alpha, eps);
  for (int col = 0; col < 4; ++col) {
    const double d = 4 - col;
    EXPECT_FLOAT_EQ(field.distance_at(0, col), static_cast<float>(d));
    EXPECT_FLOAT_EQ(field.potential_at(0, col), static_cast<float>(alpha / (d * r + eps)));
  }
  // Smallest free potential: at the farthest free cell (d = 4).
  EXPECT_NEAR(field.min_free_potential(), alpha / (4 * r + eps), 1e-12);
}

TEST(SafetyField, MinFreePotentialFindsTheFarthestCellInAnUnsampledRow) {
  // The farthest cells (d = 2) lie in row 2 only, which is not one of the sampled rows (0, 4).
  const TextMap map({"#######", ".......", ".......", ".......", "#######"});
  const SafetyField field(map.view(0.1), 1.0, 1.0);
  EXPECT_FLOAT_EQ(field.distance_at(2, 3), 2.0f);
  EXPECT_NEAR(field.min_free_potential(), 1.0 / (2 * 0.1 + 1.0), 1e-12);
}

TEST(SafetyField, MinFreePotentialMatchesAScanOfTheWholeField) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 300; ++trial) {
    const int rows = 1 + static_cast<int>(rng() % 60), cols = 1 + static_cast<int>(rng() % 60);
    const double density = (rng() % 100) / 400.0;  // 0 to 25 % obstacles
    std::vector<std::uint8_t> cells(static_cast<std::size_t>(rows) * cols);
    for (auto& c : cells) c = (rng() % 1000) < density * 1000 ? 1 : 0;
    cells[rng() % cells.size()] = 1;  // at least one obstacle
    const SafetyField field(GridView(cells, rows, cols, 0.1), 1.0, 1.0);
    double largest = 0.0;
    cv::minMaxLoc(field.distance(), nullptr, &largest);
    EXPECT_DOUBLE_EQ(field.min_free_potential(), 1.0 / (largest * 0.1 + 1.0))
        << "trial " << trial << ": " << rows << " x " << cols;
  }
}

TEST(SafetyField, MinFreePotentialOfAMapThatIsAllObstacleIsAtDistanceZero) {
  const TextMap map({"###", "###"});
  const SafetyField field(map.view(0.1), 2.0, 0.5);
  EXPECT_DOUBLE_EQ(field.min_free_potential(), 2.0 / 0.5);
}

TEST(SafetyField, OutsideTheMapIsNotAnObstacle) {
  const TextMap map({"#.....", "......"});
  const SafetyField field(map.view(), 1.0, 1.0);
  EXPECT_FLOAT_EQ(field.distance_at(0, 5), 5.0f);
  EXPECT_FLOAT_EQ(field.distance_at(1, 5), std::sqrt(26.0f));
}

TEST(SafetyField, MapWithoutObstaclesHasInfiniteDistanceAndZeroPotential) {
  const TextMap map({"...", "..."});
  const SafetyField field(map.view(), 1.0, 1.0);
  for (int r = 0; r < 2; ++r)
    for (int c = 0; c < 3; ++c) {
      EXPECT_TRUE(std::isinf(field.distance_at(r, c)));
      EXPECT_EQ(field.potential_at(r, c), 0.0f);
    }
  EXPECT_EQ(field.min_free_potential(), 0.0);
}

TEST(SafetyField, StridedViewMatchesContiguousMap) {
  // A 3 x 4 map inside a buffer with 7 bytes per row: the padding must not be read as cells.
  std::vector<std::uint8_t> padded = {0, 0, 0, 1, 9, 9, 9,  //
                                      0, 0, 0, 0, 9, 9, 9,  //
                                      0, 0, 0, 0, 9, 9, 9};
  const TextMap map({"...#", "....", "...."});
  const SafetyField strided(GridView(padded.data(), padded.size(), 3, 4, 0.1, 7), 1.0, 1.0);
  const SafetyField plain(map.view(), 1.0, 1.0);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) EXPECT_EQ(strided.distance_at(r, c), plain.distance_at(r, c));
}

TEST(GridView, RejectsBadGeometry) {
  std::vector<std::uint8_t> cells(6, 0);
  EXPECT_THROW(GridView(cells, 0, 3, 0.1), bevplan::InvalidMap);
  EXPECT_THROW(GridView(cells, 2, -1, 0.1), bevplan::InvalidMap);
  EXPECT_THROW(GridView(nullptr, 6, 2, 3, 0.1), bevplan::InvalidMap);
  EXPECT_THROW(GridView(cells, 2, 3, 0.0), bevplan::InvalidMap);
  EXPECT_THROW(GridView(cells, 2, 3, -0.1), bevplan::InvalidMap);
  EXPECT_THROW(GridView(cells, 2, 3, std::nan("")), bevplan::InvalidMap);
  EXPECT_THROW(GridView(cells.data(), cells.size(), 2, 3, 0.1, 2), bevplan::InvalidMap);
  EXPECT_THROW(GridView(cells, 1 << 14, 1 << 14, 0.1), bevplan::InvalidMap);
  // The buffer is measured before anything is read: too short for the rows, a stride past its
  // end, sizes near 2^32 (once "-1 x -1"), each named.
  EXPECT_THROW(GridView(cells, 3, 3, 0.1), bevplan::InvalidMap);
  EXPECT_THROW(GridView(cells.data(), cells.size(), 2, 3, 0.1, std::int64_t{1} << 40),
               bevplan::InvalidMap);
  try {
    GridView(cells.data(), cells.size(), (std::int64_t{1} << 32) + 3, 3, 0.1);
    FAIL() << "no error";
  } catch (const bevplan::InvalidMap& e) {
    EXPECT_NE(std::string(e.what()).find("4294967299 x 3"), std::string::npos) << e.what();
  }
  try {
    GridView(cells.data(), 5, 2, 3, 0.1);
    FAIL() << "no error";
  } catch (const bevplan::InvalidMap& e) {
    EXPECT_NE(std::string(e.what()).find("too short"), std::string::npos) << e.what();
  }
}
