#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <vector>

#include "bevplan/errors.hpp"
#include "bevplan/safety_field.hpp"
#include "grid_fixtures.hpp"
#include "windowed_distance.hpp"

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

namespace {

/// Rock (obstacle) with free roads carved into it (discs along random walks), stones on the
/// roads, and a free disc of `blob_radius` (none for 0); the map of a haul road.
std::vector<std::uint8_t> carved_rock(int rows, int cols, int roads, int blob_radius,
                                      std::mt19937& rng) {
  cv::Mat rock(rows, cols, CV_8U, cv::Scalar(1));
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < roads; ++i) {
    cv::Point2d at(u(rng) * cols, u(rng) * rows);
    double heading = u(rng) * 2 * M_PI;
    const int width = 3 + static_cast<int>(u(rng) * 40);
    for (int step = 0; step < 400; ++step) {
      heading += (u(rng) - 0.5) * 0.3;
      at += 4.0 * cv::Point2d(std::cos(heading), std::sin(heading));
      cv::circle(rock, cv::Point(at), width, cv::Scalar(0), cv::FILLED);
    }
  }
  std::bernoulli_distribution stone(0.002);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c)
      if (stone(rng)) rock.at<std::uint8_t>(r, c) = 1;
  if (blob_radius > 0)
    cv::circle(rock, cv::Point(cols / 3, rows / 2), blob_radius, cv::Scalar(0), cv::FILLED);
  return {rock.datastart, rock.dataend};
}

}  // namespace

namespace {

/// OpenCV's exact EDT of `free_space`, on its transpose where the map is too wide for it.
cv::Mat exact_distance(const cv::Mat& free_space) {
  cv::Mat distance;
  const auto transform = [](const cv::Mat& in, cv::Mat& out) {
    cv::distanceTransform(in, out, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  };
  if (free_space.cols <= bevplan::detail::kWidestExactTransform) {
    transform(free_space, distance);
    return distance;
  }
  transform(free_space.t(), distance);
  return distance.t();
}

cv::Mat free_space_of(const std::vector<std::uint8_t>& cells, int rows, int cols) {
  return cv::Mat(rows, cols, CV_8U, const_cast<std::uint8_t*>(cells.data())) == 0;
}

}  // namespace

TEST(WindowedDistance, IsOpenCvsEdtCellForCellOnRoadsThroughRock) {
  // Only windows round the free blocks are transformed; every cell must still read OpenCV's
  // exact EDT of the whole map, bit for bit: on roads of many widths (some wider than a
  // window's first halo, so that the window is grown), on a map 4,100 cells wide (OpenCV 4.6
  // computes it wrongly: it is worked on transposed), and on mostly free maps, which are
  // transformed whole.
  std::mt19937 rng(3);
  struct Case {
    int rows, cols, roads, blob;
  };
  for (const Case c : {Case{300, 4100, 3, 0}, Case{900, 700, 4, 200}, Case{1000, 1000, 6, 0},
                       Case{129, 257, 1, 0}, Case{600, 600, 300, 0}, Case{1, 300, 1, 0}}) {
    const std::vector<std::uint8_t> cells = carved_rock(c.rows, c.cols, c.roads, c.blob, rng);
    const cv::Mat free_space = free_space_of(cells, c.rows, c.cols);
    cv::Mat distance;
    bevplan::detail::windowed_distance(free_space, distance);
    ASSERT_EQ(cv::countNonZero(distance != exact_distance(free_space)), 0)
        << c.rows << " x " << c.cols;
    ASSERT_EQ(cv::countNonZero((distance != 0) & (free_space == 0)), 0);
  }
}

TEST(WindowedDistance, OnMapsWiderAndTallerThanOneTransformFarCellsReadTheLastHalo) {
  // With transforms at most 512 columns wide: a wide, short map is worked on transposed; on a
  // wide and tall one every window is at most 512 wide, and a cell more than 128 from every
  // obstacle (in a free disc of radius 300) reads 128, where every other reads its distance.
  std::mt19937 rng(4);
  for (const int rows : {300, 700}) {
    const std::vector<std::uint8_t> cells = carved_rock(rows, 1500, 4, 250, rng);
    const cv::Mat free_space = free_space_of(cells, rows, 1500);
    cv::Mat distance;
    bevplan::detail::windowed_distance(free_space, distance, 512);
    cv::Mat expected = exact_distance(free_space);
    if (rows > 512) cv::min(expected, 128.0, expected);
    ASSERT_EQ(cv::countNonZero(distance != expected), 0) << rows;
    if (rows > 512) ASSERT_GT(cv::countNonZero(expected == 128.0), 1000);
  }
  // No obstacle at all: +inf everywhere.
  cv::Mat distance;
  bevplan::detail::windowed_distance(cv::Mat(40, 700, CV_8U, cv::Scalar(255)), distance, 512);
  ASSERT_EQ(cv::countNonZero(distance != std::numeric_limits<float>::infinity()), 0);
}
