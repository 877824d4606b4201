#pragma once
// The paper's safety potential field: Euclidean distance to the nearest obstacle (OpenCV's exact
// EDT) and the potential alpha / (d * resolution + eps) derived from it.
#include <opencv2/core.hpp>

#include "bevplan/grid_view.hpp"

namespace bevplan {

class SafetyField {
 public:
  SafetyField() = default;
  /// Computes the field for `grid`. Cells outside the map are not obstacles; a map without any
  /// obstacle has distance +inf everywhere and potential 0.
  SafetyField(const GridView& grid, double alpha, double eps);

  /// Distance in cells to the nearest obstacle cell centre (0 on obstacles), CV_32F.
  const cv::Mat& distance() const noexcept { return distance_; }
  /// Potential alpha / (d * r + eps) per cell, CV_32F (alpha / eps on obstacles).
  const cv::Mat& potential() const noexcept { return potential_; }
  float distance_at(int row, int col) const { return distance_.at<float>(row, col); }
  float potential_at(int row, int col) const { return potential_.at<float>(row, col); }
  /// The smallest potential of any free cell: a lower bound on the potential paid per step.
  double min_free_potential() const noexcept { return min_free_potential_; }

 private:
  cv::Mat distance_;
  cv::Mat potential_;
  double min_free_potential_ = 0.0;
};

/// Distance transform alone (cells), as used by SafetyField.
cv::Mat distance_to_obstacles(const GridView& grid);

}  // namespace bevplan
