#include "bevplan/safety_field.hpp"

#include <algorithm>
#include <cstdint>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "huge_pages.hpp"
#include "windowed_distance.hpp"

namespace bevplan {

namespace {

/// The field's buffers are written in full: huge pages make a fresh one as fast to write as
/// memory already faulted in.
void advise_huge_pages(const cv::Mat& m) {
  detail::advise_huge_pages(const_cast<uchar*>(m.datastart),
                            static_cast<std::size_t>(m.dataend - m.datastart));
}

/// The free-space mask OpenCV's EDT wants (free 255, obstacle 0); the grid is viewed, not copied.
cv::Mat free_space_of(const GridView& grid) {
  const cv::Mat cells(grid.rows(), grid.cols(), CV_8U, const_cast<std::uint8_t*>(grid.data()),
                      static_cast<std::size_t>(grid.row_stride()));
  cv::Mat free_space(grid.rows(), grid.cols(), CV_8U);
  advise_huge_pages(free_space);
  cv::compare(cells, 0, free_space, cv::CMP_EQ);
  return free_space;
}

cv::Mat distance_of(const cv::Mat& free_space) {
  // OpenCV treats outside the image as free, as the paper's field does.
  cv::Mat distance(free_space.size(), CV_32F);
  advise_huge_pages(distance);
  detail::windowed_distance(free_space, distance);
  return distance;
}

/// The largest value of a distance field, reading about a quarter of it. A Euclidean distance
/// changes by at most one cell from a row to the next, so a row between sampled rows a and b
/// can beat the best sampled value only if min(max_a + (r - a), max_b + (b - r)) does; only such
/// rows are read, where a full minMaxLoc would read every cell.
double largest_distance(const cv::Mat& distance) {
  constexpr int kStride = 4;
  const int last = distance.rows - 1;
  const auto row_max = [&](int r) {
    double m = 0.0;
    cv::minMaxLoc(distance.row(r), nullptr, &m);
    return m;
  };
  // Sampled rows: 0, 4, 8, ... and the last. All are read first, so that the best value is
  // as large as it gets before any row between them is considered.
  const auto sampled_row = [&](std::size_t i) {
    return std::min(static_cast<int>(i) * kStride, last);
  };
  std::vector<double> sampled_max(static_cast<std::size_t>((last + kStride - 1) / kStride) + 1);
  double best = 0.0;
  for (std::size_t i = 0; i < sampled_max.size(); ++i)
    best = std::max(best, sampled_max[i] = row_max(sampled_row(i)));
  constexpr double kSlack = 1e-3;  // the field is float: a step may read a hair above 1
  for (std::size_t i = 0; i + 1 < sampled_max.size(); ++i) {
    const int a = sampled_row(i), b = sampled_row(i + 1);
    for (int r = a + 1; r < b; ++r)
      if (std::min(sampled_max[i] + (r - a), sampled_max[i + 1] + (b - r)) + kSlack > best)
        best = std::max(best, row_max(r));
  }
  return best;
}

}  // namespace

cv::Mat distance_to_obstacles(const GridView& grid) { return distance_of(free_space_of(grid)); }

SafetyField::SafetyField(const GridView& grid, double alpha, double eps)
    : alpha_(alpha), eps_(eps), resolution_(grid.resolution()) {
  distance_ = distance_to_obstacles(grid);  // +inf everywhere on a map without obstacles
}

const cv::Mat& SafetyField::potential() const {
  std::call_once(lazy_->potential_once, [this] {
    // alpha / (d * r + eps) with OpenCV's vectorised arithmetic; alpha / inf is 0.
    cv::Mat& p = lazy_->potential;
    distance_.convertTo(p, CV_32F, resolution_, eps_);
    cv::divide(alpha_, p, p, CV_32F);
  });
  return lazy_->potential;
}

double SafetyField::min_free_potential() const {
  // Only the paper search needs it (as a bound): the other profiles do not pay for the scan.
  std::call_once(lazy_->min_potential_once, [this] {
    // 0 on a map without obstacles, whose distances are +inf.
    lazy_->min_potential = alpha_ / (largest_distance(distance_) * resolution_ + eps_);
  });
  return lazy_->min_potential;
}

}  // namespace bevplan
