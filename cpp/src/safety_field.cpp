#include "bevplan/safety_field.hpp"

#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

namespace bevplan {

cv::Mat distance_to_obstacles(const GridView& grid) {
  // cv::Mat over the caller's buffer (no copy); free cells become 255, obstacles 0.
  const cv::Mat cells(grid.rows(), grid.cols(), CV_8U, const_cast<std::uint8_t*>(grid.data()),
                      static_cast<std::size_t>(grid.row_stride()));
  cv::Mat free_space;
  cv::compare(cells, 0, free_space, cv::CMP_EQ);
  // OpenCV treats outside the image as free, as the paper's field does.
  cv::Mat distance;
  cv::distanceTransform(free_space, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  return distance;
}

namespace {

/// Without any obstacle OpenCV reports a large finite sentinel; no real distance exceeds the
/// map's diagonal.
bool has_no_obstacle(double max_distance, const GridView& grid) {
  return max_distance > std::hypot(grid.rows(), grid.cols()) + 1.0;
}

}  // namespace

SafetyField::SafetyField(const GridView& grid, double alpha, double eps)
    : distance_(distance_to_obstacles(grid)), alpha_(alpha), eps_(eps),
      resolution_(grid.resolution()) {
  double dmax = 0.0;
  cv::minMaxLoc(distance_, nullptr, &dmax);
  if (has_no_obstacle(dmax, grid)) {
    distance_.setTo(std::numeric_limits<float>::infinity());
    dmax = std::numeric_limits<double>::infinity();
  }
  min_free_potential_ = alpha / (dmax * resolution_ + eps);  // 0 on an obstacle-free map
}

const cv::Mat& SafetyField::potential() const {
  std::call_once(lazy_->once, [this] {
    // alpha / (d * r + eps) with OpenCV's vectorised arithmetic; alpha / inf is 0.
    cv::Mat& p = lazy_->potential;
    distance_.convertTo(p, CV_32F, resolution_, eps_);
    cv::divide(alpha_, p, p, CV_32F);
  });
  return lazy_->potential;
}

}  // namespace bevplan
