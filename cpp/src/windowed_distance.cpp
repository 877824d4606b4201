#include "windowed_distance.hpp"

#include <algorithm>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace bevplan::detail {

namespace {

constexpr int kBlock = 128;     ///< block side (cells)
constexpr int kFirstHalo = 64;  ///< cells: a road's half width at 0.1 m is about this or less
constexpr double kWorth = 0.6;  ///< the windows must cover less of the map than this

/// Consecutive blocks of each row of blocks that all hold a free cell, in cells.
std::vector<cv::Rect> runs_of_free_blocks(const cv::Mat& free_space) {
  std::vector<cv::Rect> runs;
  const int blocks = (free_space.cols + kBlock - 1) / kBlock;
  for (int top = 0; top < free_space.rows; top += kBlock) {
    const int height = std::min(kBlock, free_space.rows - top);
    int start = -1;
    for (int b = 0; b <= blocks; ++b) {  // one past the last: it closes an open run
      const int left = b * kBlock;
      const bool free =
          b < blocks && cv::countNonZero(free_space(cv::Rect(
                            left, top, std::min(kBlock, free_space.cols - left), height))) > 0;
      if (free && start < 0) start = left;
      if (!free && start >= 0) {
        runs.emplace_back(start, top, std::min(left, free_space.cols) - start, height);
        start = -1;
      }
    }
  }
  return runs;
}

cv::Rect grown(const cv::Rect& r, int halo, const cv::Size& map) {
  return (r - cv::Point(halo, halo) + cv::Size(2 * halo, 2 * halo)) & cv::Rect({0, 0}, map);
}

void transform(const cv::Mat& free_space, cv::Mat& distance) {
  cv::distanceTransform(free_space, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
}

/// Transforms `run` into `distance` in windows `halo` wider, growing `halo` until every
/// distance comes out below it or the window is the whole map. On a map wider than `widest` the
/// run is cut into pieces whose windows are at most that wide, and the halo stops at widest / 4,
/// where a distance at least that is stored as that.
void transform_run(const cv::Mat& free_space, const cv::Rect& run, int widest, int& halo,
                   cv::Mat& distance) {
  const cv::Rect whole({0, 0}, free_space.size());
  const bool capped = free_space.cols > widest;
  const int farthest = widest / 4;
  cv::Mat window;
  for (;;) {
    const int longest = capped ? std::max(1, widest - 2 * halo) : run.width;
    bool exact = true;
    for (int left = run.x; left < run.x + run.width && exact; left += longest) {
      const cv::Rect piece(left, run.y, std::min(longest, run.x + run.width - left), run.height);
      const cv::Rect w = grown(piece, halo, free_space.size());
      transform(free_space(w), window);
      cv::Mat part = window(piece - w.tl());
      double largest = 0.0;
      cv::minMaxLoc(part, nullptr, &largest);
      exact = largest < halo || w == whole;
      if (!exact && capped && halo >= farthest) {
        cv::min(part, static_cast<double>(halo), part);
        exact = true;
      }
      if (exact) part.copyTo(distance(piece));
    }
    if (exact) return;
    halo = capped ? std::min(2 * halo, farthest) : 2 * halo;
  }
}

}  // namespace

void windowed_distance(const cv::Mat& free_space, cv::Mat& distance, int widest) {
  distance.create(free_space.size(), CV_32F);
  if (cv::countNonZero(free_space) == static_cast<int>(free_space.total())) {
    distance.setTo(std::numeric_limits<float>::infinity());
    return;
  }
  if (free_space.cols > widest && free_space.rows <= widest) {
    cv::Mat transposed;
    windowed_distance(free_space.t(), transposed, widest);
    cv::transpose(transposed, distance);
    return;
  }
  const std::vector<cv::Rect> runs = runs_of_free_blocks(free_space);
  double covered = 0.0;
  for (const cv::Rect& run : runs) covered += grown(run, kFirstHalo, free_space.size()).area();
  if (covered >= kWorth * static_cast<double>(free_space.total()) && free_space.cols <= widest) {
    transform(free_space, distance);
    return;
  }
  distance.setTo(0.0f);   // rock, but for the runs
  int halo = kFirstHalo;  // kept once grown: the next runs are likely as wide
  for (const cv::Rect& run : runs) transform_run(free_space, run, widest, halo, distance);
}

}  // namespace bevplan::detail
