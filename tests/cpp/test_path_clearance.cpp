#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <opencv2/core.hpp>
#include <random>
#include <thread>
#include <tuple>
#include <utility>
#include <vector>

#include "bevplan/errors.hpp"
#include "bevplan/planner.hpp"
#include "bevplan/safety_field.hpp"
#include "grid_fixtures.hpp"
#include "row_obstacles.hpp"

using namespace bevplan;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::vector<std::uint8_t> random_cells(std::mt19937& rng, int rows, int cols, double density) {
  std::vector<std::uint8_t> cells(static_cast<std::size_t>(rows) * cols);
  std::bernoulli_distribution rock(density);
  for (auto& c : cells) c = rock(rng) ? 1 : 0;
  return cells;
}

/// scipy's map_coordinates (order 1, mode "nearest") over OpenCV's EDT, at every sample of the
/// polyline (the vertices, and pieces of at most half a cell), written out without shortcuts.
double brute_force(const cv::Mat& edt, const PointMatrix& points, double r) {
  const auto at = [&](double row, double col) {
    const int r0 = static_cast<int>(std::floor(row)), c0 = static_cast<int>(std::floor(col));
    double value = 0.0;
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j) {
        const double w = (i ? row - r0 : 1 - (row - r0)) * (j ? col - c0 : 1 - (col - c0));
        const int rr = std::clamp(r0 + i, 0, edt.rows - 1),
                  cc = std::clamp(c0 + j, 0, edt.cols - 1);
        value += w * edt.at<float>(rr, cc);
      }
    return value;
  };
  double best = at(points(0, 1) / r, points(0, 0) / r);
  for (Eigen::Index i = 1; i < points.rows(); ++i) {
    const double dx = (points(i, 0) - points(i - 1, 0)) / r;
    const double dy = (points(i, 1) - points(i - 1, 1)) / r;
    const int pieces = std::max(1, static_cast<int>(std::ceil(std::hypot(dx, dy) / 0.5)));
    for (int k = 1; k <= pieces; ++k)
      best = std::min(
          best, at(points(i - 1, 1) / r + dy * k / pieces, points(i - 1, 0) / r + dx * k / pieces));
  }
  return best * r;
}

}  // namespace

TEST(RowObstacles, DistancesAreOpenCvsExactEdt) {
  std::mt19937 rng(3);
  for (const double density : {0.0005, 0.01, 0.2}) {
    const int rows = 90, cols = 130;
    const auto cells = random_cells(rng, rows, cols, density);
    const GridView grid(cells, rows, cols, 0.1);
    const cv::Mat edt = distance_to_obstacles(grid);
    const RowObstacles tables(grid);
    for (int row = 0; row < rows; ++row)
      for (int col = 0; col < cols; ++col) {
        const double expected = edt.at<float>(row, col);
        ASSERT_NEAR(tables.distance(row, col, kInf), expected, 1e-4) << row << " " << col;
        // Capped: exact below the cap, at least the cap above it.
        const double capped = tables.distance(row, col, 3.0);
        if (expected < 3.0)
          ASSERT_NEAR(capped, expected, 1e-4);
        else
          ASSERT_GE(capped, 3.0);
      }
  }
}

namespace {

/// The nearest obstacle columns at or after and at or before every cell of a row, by scanning.
std::pair<std::vector<int>, std::vector<int>> scanned(const std::uint8_t* line, int cols) {
  std::vector<int> next(static_cast<std::size_t>(cols)), previous(next.size());
  for (int col = 0; col < cols; ++col) {
    int after = col, before = col;
    while (after < cols && line[after] == 0) ++after;
    while (before >= 0 && line[before] == 0) --before;
    next[static_cast<std::size_t>(col)] = after;
    previous[static_cast<std::size_t>(col)] = before;
  }
  return {next, previous};
}

}  // namespace

TEST(RowObstacles, NextAndPreviousAreTheNearestObstacleColumnsByBruteForce) {
  // Maps of several widths and densities from none to nearly full, obstacle cells of any
  // non-zero value; the rows are read in a shuffled order (each is filled when first read).
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> value(1, 255);
  for (const int cols : {1, 2, 9, 130}) {
    for (const double density : {0.0, 0.02, 0.3, 0.97}) {
      const int rows = 6;
      auto cells = random_cells(rng, rows, cols, density);
      for (auto& c : cells)
        if (c != 0) c = static_cast<std::uint8_t>(value(rng));
      const RowObstacles tables(GridView(cells, rows, cols, 0.1));
      std::vector<int> order(rows);
      for (int row = 0; row < rows; ++row) order[static_cast<std::size_t>(row)] = row;
      std::shuffle(order.begin(), order.end(), rng);
      for (const int row : order) {
        const auto [next, previous] = scanned(&cells[static_cast<std::size_t>(row) * cols], cols);
        for (int col = 0; col < cols; ++col) {
          ASSERT_EQ(tables.next(row, col), next[static_cast<std::size_t>(col)])
              << row << " " << col;
          ASSERT_EQ(tables.previous(row, col), previous[static_cast<std::size_t>(col)])
              << row << " " << col;
        }
      }
    }
  }
}

TEST(RowObstacles, ThreadsReadingFreshTablesAtOnceSeeTheirRowsFilled) {
  // Four threads read every row of the same fresh tables, released together, two from row 0 on
  // and two from the middle: pairs fill the same rows at once, and each reads rows the others
  // filled (ThreadSanitizer runs this test too).
  std::mt19937 rng(13);
  const int rows = 64, cols = 300;
  const auto cells = random_cells(rng, rows, cols, 0.05);
  const RowObstacles tables(GridView(cells, rows, cols, 0.1));
  std::vector<std::vector<int>> next(rows), previous(rows);
  for (int row = 0; row < rows; ++row)
    std::tie(next[static_cast<std::size_t>(row)], previous[static_cast<std::size_t>(row)]) =
        scanned(&cells[static_cast<std::size_t>(row) * cols], cols);
  std::atomic<int> wrong{0}, waiting{4};
  std::vector<std::thread> readers;
  for (int t = 0; t < 4; ++t)
    readers.emplace_back([&, t] {
      --waiting;
      while (waiting > 0) std::this_thread::yield();
      for (int k = 0; k < rows; ++k) {
        const int row = (k + (t % 2) * rows / 2) % rows;
        const auto r = static_cast<std::size_t>(row);
        for (int col = 0; col < cols; ++col)
          wrong += tables.next(row, col) != next[r][static_cast<std::size_t>(col)] ||
                   tables.previous(row, col) != previous[r][static_cast<std::size_t>(col)];
      }
    });
  for (auto& reader : readers) reader.join();
  EXPECT_EQ(wrong, 0);
}

TEST(RowObstacles, AMapWiderThan32767ColumnsKeepsItsDistances) {
  // Columns beyond 16 bits, against every obstacle by brute force (OpenCV's float EDT drifts by
  // 1e-4 of the distance at this width).
  std::mt19937 rng(5);
  const int rows = 3, cols = 32767 + 40;
  const auto cells = random_cells(rng, rows, cols, 0.001);
  const RowObstacles tables(GridView(cells, rows, cols, 0.1));
  std::vector<std::pair<int, int>> obstacles;
  for (int row = 0; row < rows; ++row)
    for (int col = 0; col < cols; ++col)
      if (cells[static_cast<std::size_t>(row) * cols + col] != 0) obstacles.emplace_back(row, col);
  ASSERT_FALSE(obstacles.empty());
  for (int row = 0; row < rows; ++row)
    for (int col = 0; col < cols; col += 7) {
      double expected = kInf;
      for (const auto& [r, c] : obstacles)
        expected = std::min(expected, std::hypot(r - row, c - col));
      ASSERT_DOUBLE_EQ(tables.distance(row, col, kInf), expected) << row << " " << col;
    }
  // The last column: the sentinel "no obstacle after" is cols itself.
  EXPECT_EQ(tables.next(0, cols - 1), cells[cols - 1] != 0 ? cols - 1 : cols);
}

TEST(RowObstacles, AMapWithoutObstaclesIsInfinitelyFar) {
  const std::vector<std::uint8_t> cells(12 * 9, 0);
  const RowObstacles tables(GridView(cells, 12, 9, 0.1));
  EXPECT_EQ(tables.distance(5, 4, kInf), kInf);
}

TEST(PathClearance, AlongAWallIsTheDistanceToIt) {
  // A wall on row 0; the path runs along row 3, 0.3 m from it, then dips to row 1 between
  // vertices only (the samples between them see the dip).
  const test::TextMap map({
      "##############################",
      "..............................",
      "..............................",
      "..............................",
      "..............................",
  });
  for (const Profile profile : {Profile::AStar, Profile::Paper}) {
    PlannerConfig config;
    config.profile = profile;
    const Planner planner(map.view(0.1), config);
    PointMatrix along(2, 2);
    along << 0.2, 0.3, 2.7, 0.3;
    EXPECT_NEAR(planner.min_clearance_along(along), 0.3, 1e-6);
    PointMatrix dip(3, 2);
    dip << 0.2, 0.3, 1.5, 0.1, 2.7, 0.3;
    EXPECT_NEAR(planner.min_clearance_along(dip), 0.1, 1e-6);
    EXPECT_EQ(planner.min_clearance_along(PointMatrix(0, 2)), kInf);
  }
}

TEST(PathClearance, BothProfilesMatchTheInterpolatedEdtAtEverySample) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> x(-0.3, 13.3), y(-0.3, 9.3);
  std::uniform_int_distribution<int> count(1, 40);
  for (int trial = 0; trial < 60; ++trial) {
    const int rows = 90, cols = 130;
    const auto cells = random_cells(rng, rows, cols, trial % 3 == 0 ? 0.002 : 0.02);
    const GridView grid(cells, rows, cols, 0.1);
    const cv::Mat edt = distance_to_obstacles(grid);
    PointMatrix points(count(rng), 2);
    for (Eigen::Index i = 0; i < points.rows(); ++i) points.row(i) << x(rng), y(rng);
    const double expected = brute_force(edt, points, 0.1);
    for (const Profile profile : {Profile::AStar, Profile::Paper}) {
      PlannerConfig config;
      config.profile = profile;
      const Planner planner(grid, config);
      ASSERT_NEAR(planner.min_clearance_along(points), expected, 1e-5) << trial;
    }
  }
}

TEST(PathClearance, AMapWithoutObstaclesHasInfiniteClearance) {
  const std::vector<std::uint8_t> cells(20 * 20, 0);
  for (const Profile profile : {Profile::AStar, Profile::Paper}) {
    PlannerConfig config;
    config.profile = profile;
    const Planner planner(GridView(cells, 20, 20, 0.1), config);
    PointMatrix points(2, 2);
    points << 0.1, 0.1, 1.5, 1.2;
    EXPECT_EQ(planner.min_clearance_along(points), kInf);
  }
}

TEST(PathClearance, PointsFarOffTheMapOrNotFiniteAreRefused) {
  const Planner planner(test::TextMap({"#....", "....."}).view(0.1));
  PointMatrix points(2, 2);
  points << 0.1, 0.1, std::nan(""), 0.1;
  EXPECT_THROW(planner.min_clearance_along(points), OutOfBounds);
  points << 0.1, 0.1, 1e9, 0.1;
  EXPECT_THROW(planner.min_clearance_along(points), OutOfBounds);
}
