#include "windowed_distance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace bevplan::detail {

namespace {

constexpr int kBlock = 128;     ///< block side (cells)
constexpr int kFirstHalo = 64;  ///< cells: a road's half width at 0.1 m is about this or less
constexpr double kWorth = 0.6;  ///< the windows must cover less of the map than this

cv::Rect grown(const cv::Rect& r, int halo, const cv::Size& map) {
  return (r - cv::Point(halo, halo) + cv::Size(2 * halo, 2 * halo)) & cv::Rect({0, 0}, map);
}

/// Adds a run of free blocks to the rectangles to transform: joined to the one whose window,
/// grown to take it in too, saves the most on the two windows apart, else on its own. Runs of
/// neighbouring rows of blocks along one road overlap, and their windows' halos with them.
void add_run(std::vector<cv::Rect>& rects, const cv::Rect& run, const cv::Size& map,
             double& covered) {
  const auto window = [&](const cv::Rect& r) {
    return static_cast<double>(grown(r, kFirstHalo, map).area());
  };
  double best_saving = 0.0;
  std::size_t best = rects.size();
  for (std::size_t i = 0; i < rects.size(); ++i) {
    const double saving = window(rects[i]) + window(run) - window(rects[i] | run);
    if (saving > best_saving) {
      best_saving = saving;
      best = i;
    }
  }
  if (best == rects.size()) {
    rects.push_back(run);
    covered += window(run);
    return;
  }
  covered += window(rects[best] | run) - window(rects[best]);
  rects[best] |= run;
}

/// Rectangles that hold every block holding a free cell (consecutive such blocks of a row of
/// blocks form a run; runs are joined by add_run), in cells; the scan stops once their first
/// windows cover `enough` cells.
std::vector<cv::Rect> rects_of_free_blocks(const cv::Mat& free_space, double enough,
                                           double& covered) {
  std::vector<cv::Rect> rects;
  covered = 0.0;
  const int blocks = (free_space.cols + kBlock - 1) / kBlock;
  for (int top = 0; top < free_space.rows && covered < enough; top += kBlock) {
    const int height = std::min(kBlock, free_space.rows - top);
    int start = -1;
    for (int b = 0; b <= blocks; ++b) {  // one past the last: it closes an open run
      const int left = b * kBlock;
      const bool free =
          b < blocks && cv::countNonZero(free_space(cv::Rect(
                            left, top, std::min(kBlock, free_space.cols - left), height))) > 0;
      if (free && start < 0) start = left;
      if (!free && start >= 0) {
        const cv::Rect run(start, top, std::min(left, free_space.cols) - start, height);
        add_run(rects, run, free_space.size(), covered);
        start = -1;
      }
    }
  }
  return rects;
}

void transform(const cv::Mat& free_space, cv::Mat& distance) {
  cv::distanceTransform(free_space, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
}

/// Transforms `rect` into `distance` in windows `halo` wider, growing `halo` until every
/// distance comes out below it or the window is the whole map. On a map wider than `widest` the
/// rectangle is cut into pieces whose windows are at most that wide, and the halo stops at widest /
/// 4, where a distance at least that is stored as that.
void transform_rect(const cv::Mat& free_space, const cv::Rect& rect, int widest, int& halo,
                    cv::Mat& distance) {
  const cv::Rect whole({0, 0}, free_space.size());
  const bool capped = free_space.cols > widest;
  const int farthest = widest / 4;
  cv::Mat window;
  for (;;) {
    const int longest = capped ? std::max(1, widest - 2 * halo) : rect.width;
    bool exact = true;
    for (int left = rect.x; left < rect.x + rect.width && exact; left += longest) {
      const cv::Rect piece(left, rect.y, std::min(longest, rect.x + rect.width - left),
                           rect.height);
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
  if (free_space.cols > widest && free_space.rows <= widest) {
    cv::Mat transposed;
    windowed_distance(free_space.t(), transposed, widest);
    cv::transpose(transposed, distance);
    return;
  }
  const double total = static_cast<double>(free_space.total());
  const bool whole_is_exact = free_space.cols <= widest;
  // Where the whole map may be transformed at once, the scan stops once it is worth it.
  constexpr double kNever = std::numeric_limits<double>::infinity();
  double covered = 0.0;
  const std::vector<cv::Rect> rects =
      rects_of_free_blocks(free_space, whole_is_exact ? kWorth * total : kNever, covered);
  if (whole_is_exact && covered >= kWorth * total) {
    transform(free_space, distance);
    // Without any obstacle OpenCV reports a large finite sentinel in every cell; with one, no
    // distance exceeds the map's diagonal, so one cell tells.
    if (distance.at<float>(0, 0) > std::hypot(free_space.rows, free_space.cols) + 1.0)
      distance.setTo(std::numeric_limits<float>::infinity());
    return;
  }
  if (cv::countNonZero(free_space) == static_cast<int>(free_space.total())) {
    distance.setTo(std::numeric_limits<float>::infinity());  // no obstacle: no window would end
    return;
  }
  distance.setTo(0.0f);   // rock, but for the rectangles
  int halo = kFirstHalo;  // kept once grown: the next rectangles are likely as wide
  // Rectangles may overlap: a cell in two of them reads the same from either window.
  for (const cv::Rect& rect : rects) transform_rect(free_space, rect, widest, halo, distance);
}

}  // namespace bevplan::detail
