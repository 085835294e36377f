#include "ffrs_core/grid_map.hpp"

#include <cmath>
#include <utility>

namespace ffrs {

std::optional<GridMap> GridMap::create(int width, int height, double resolution, Point2 origin,
                                       std::vector<std::uint8_t> blocked, std::string* error,
                                       std::int64_t max_cells) {
  auto fail = [&](std::string what) -> std::optional<GridMap> {
    if (error) *error = std::move(what);
    return std::nullopt;
  };
  if (width <= 0 || height <= 0) return fail("map width and height must be positive");
  const std::int64_t n = static_cast<std::int64_t>(width) * height;
  if (n > max_cells)
    return fail("map has " + std::to_string(n) + " cells, more than the limit of " +
                std::to_string(max_cells));
  if (!std::isfinite(resolution) || resolution <= 0.0)
    return fail("map resolution must be finite and positive");
  if (resolution < kMinResolution || resolution > kMaxResolution)
    return fail("map resolution " + std::to_string(resolution) + " m is outside [" +
                std::to_string(kMinResolution) + ", " + std::to_string(kMaxResolution) + "] m");
  if (!std::isfinite(origin.x) || !std::isfinite(origin.y))
    return fail("map origin must be finite");
  if (std::abs(origin.x) > kMaxOrigin || std::abs(origin.y) > kMaxOrigin)
    return fail("map origin is more than 1e7 m from 0");
  if (static_cast<std::int64_t>(blocked.size()) != n)
    return fail("map data has " + std::to_string(blocked.size()) +
                " cells, expected width*height = " + std::to_string(n));
  GridMap m;
  m.width_ = width;
  m.height_ = height;
  m.resolution_ = resolution;
  m.origin_ = origin;
  m.cells_ = std::move(blocked);
  for (auto& c : m.cells_) c = c ? 1 : 0;
  return m;
}

}  // namespace ffrs
