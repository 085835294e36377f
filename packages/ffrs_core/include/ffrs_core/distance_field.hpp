/**
 * @file distance_field.hpp
 * @brief Exact Euclidean distance transform of a GridMap (Felzenszwalb & Huttenlocher, 2012).
 *
 * For each cell the distance [m] from its centre to the centre of the nearest blocked cell and
 * that cell's index. The border of the grid counts as blocked (one ring of virtual cells just
 * outside), so leaving the map is treated like hitting an obstacle.
 */
#pragma once

#include <cstdint>
#include <vector>

#include "ffrs_core/grid_map.hpp"

namespace ffrs {

/// @brief Distance to the nearest blocked cell centre, computed once per map.
class DistanceField {
 public:
  explicit DistanceField(const GridMap& map);

  /// Distance [m] from the centre of cell (i, j) to the nearest blocked cell centre;
  /// 0 for blocked and out-of-bounds cells.
  float distance(int i, int j) const {
    if (i < 0 || j < 0 || i >= width_ || j >= height_) return 0.0f;
    return dist_[static_cast<std::size_t>(j) * width_ + i];
  }
  /// Centre [m] of the blocked cell nearest to cell (i, j) (may be a virtual cell beyond the
  /// border). Undefined for out-of-bounds (i, j).
  Point2 nearest_obstacle(int i, int j) const;

 private:
  int width_ = 0;
  int height_ = 0;
  double res_ = 1.0;
  Point2 origin_{};
  std::vector<float> dist_;
  std::vector<std::int32_t> near_;  // index into the padded grid (width+2) x (height+2)
};

}  // namespace ffrs
