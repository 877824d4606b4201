#include "bevplan/safety_field.hpp"

#include <limits>
#include <opencv2/imgproc.hpp>

namespace bevplan {

cv::Mat distance_to_obstacles(const GridView& grid) {
  // cv::Mat over the caller's buffer (no copy); free cells become 255, obstacles 0.
  const cv::Mat cells(grid.rows(), grid.cols(), CV_8U, const_cast<std::uint8_t*>(grid.data()),
                      static_cast<std::size_t>(grid.row_stride()));
  cv::Mat free_space;
  cv::compare(cells, 0, free_space, cv::CMP_EQ);
  cv::Mat distance;
  if (cv::countNonZero(free_space) == static_cast<int>(grid.cell_count())) {
    // No obstacle at all: OpenCV would report a large finite sentinel.
    distance.create(grid.rows(), grid.cols(), CV_32F);
    distance.setTo(std::numeric_limits<float>::infinity());
    return distance;
  }
  // OpenCV treats outside the image as free, as the paper's field does.
  cv::distanceTransform(free_space, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  return distance;
}

SafetyField::SafetyField(const GridView& grid, double alpha, double eps)
    : distance_(distance_to_obstacles(grid)) {
  potential_.create(distance_.size(), CV_32F);
  const double r = grid.resolution();
  double dmax = 0.0;
  for (int row = 0; row < distance_.rows; ++row) {
    const float* d = distance_.ptr<float>(row);
    float* p = potential_.ptr<float>(row);
    for (int col = 0; col < distance_.cols; ++col) {
      // alpha / (inf + eps) is 0: an obstacle-free map has no potential.
      p[col] = static_cast<float>(alpha / (static_cast<double>(d[col]) * r + eps));
      if (d[col] > dmax) dmax = d[col];
    }
  }
  min_free_potential_ = alpha / (dmax * r + eps);
}

}  // namespace bevplan
