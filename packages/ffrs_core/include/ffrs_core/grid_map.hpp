/**
 * @file grid_map.hpp
 * @brief Binary occupancy grid (blocked / free) in the ROS map convention.
 *
 * Cell (i, j), column i and row j counted from the bottom, covers
 * [ox + i*res, ox + (i+1)*res] x [oy + j*res, oy + (j+1)*res]. Unknown cells are stored as blocked.
 * Everything outside the grid counts as blocked.
 */
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "ffrs_core/types.hpp"

namespace ffrs {

/// @brief Immutable occupancy grid; build it with GridMap::create(), which validates its input.
class GridMap {
 public:
  /// Largest accepted number of cells (memory guard against absurd dimensions).
  static constexpr std::int64_t kDefaultMaxCells = 100'000'000;
  /// Accepted cell edges [m]: 1 mm to 1 km, so that cell indices of points on or near the map
  /// stay far from integer overflow.
  static constexpr double kMinResolution = 1e-3;
  static constexpr double kMaxResolution = 1e3;
  /// Largest accepted |origin.x|, |origin.y| [m] (10,000 km: any projected map frame).
  static constexpr double kMaxOrigin = 1e7;

  /**
   * @brief Builds a grid from row-major cells, row 0 at the bottom (j = 0).
   * @param width, height  number of cells (> 0)
   * @param resolution     cell edge [m] in [kMinResolution, kMaxResolution]
   * @param origin         map-frame position of the lower-left corner of cell (0, 0) [m],
   *                       each coordinate within +-kMaxOrigin
   * @param blocked        width*height values, non-zero = occupied or unknown
   * @param error          receives a human-readable reason when the result is empty
   * @param max_cells      upper bound on width*height
   */
  static std::optional<GridMap> create(int width, int height, double resolution, Point2 origin,
                                       std::vector<std::uint8_t> blocked, std::string* error,
                                       std::int64_t max_cells = kDefaultMaxCells);

  int width() const { return width_; }
  int height() const { return height_; }
  double resolution() const { return resolution_; }        ///< [m]
  Point2 origin() const { return origin_; }                ///< [m]
  double size_x() const { return width_ * resolution_; }   ///< [m]
  double size_y() const { return height_ * resolution_; }  ///< [m]

  bool in_bounds(int i, int j) const { return i >= 0 && j >= 0 && i < width_ && j < height_; }
  /// True for occupied/unknown cells and for every cell outside the grid.
  bool blocked(int i, int j) const {
    return !in_bounds(i, j) || cells_[static_cast<std::size_t>(j) * width_ + i] != 0;
  }
  std::size_t index(int i, int j) const { return static_cast<std::size_t>(j) * width_ + i; }

  /// Cell containing a map-frame point (may be out of bounds).
  int cell_x(double x) const { return static_cast<int>(std::floor((x - origin_.x) / resolution_)); }
  int cell_y(double y) const { return static_cast<int>(std::floor((y - origin_.y) / resolution_)); }
  /// Map-frame centre of cell (i, j) [m].
  Point2 cell_center(int i, int j) const {
    return {origin_.x + (i + 0.5) * resolution_, origin_.y + (j + 0.5) * resolution_};
  }
  /// True when the point lies inside the grid rectangle.
  bool contains(double x, double y) const {
    return x >= origin_.x && y >= origin_.y && x <= origin_.x + size_x() &&
           y <= origin_.y + size_y();
  }

  const std::vector<std::uint8_t>& cells() const { return cells_; }

 private:
  GridMap() = default;
  int width_ = 0;
  int height_ = 0;
  double resolution_ = 1.0;
  Point2 origin_{};
  std::vector<std::uint8_t> cells_;
};

}  // namespace ffrs
