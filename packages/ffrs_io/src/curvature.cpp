#include "ffrs_io/curvature.hpp"

#include <cmath>
#include <limits>

namespace ffrs::io {
namespace {
constexpr double kDegenerateSegment = 1e-9;  // [m] shorter segments have no direction
}  // namespace

std::vector<double> discrete_curvature(const ffrs::Path& path) {
  const std::size_t n = path.size();
  std::vector<double> kappa(n, 0.0);
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double ax = path[i].x - path[i - 1].x, ay = path[i].y - path[i - 1].y;
    const double bx = path[i + 1].x - path[i].x, by = path[i + 1].y - path[i].y;
    const double len_a = std::hypot(ax, ay);
    if (len_a < kDegenerateSegment || std::hypot(bx, by) < kDegenerateSegment) {
      kappa[i] = std::numeric_limits<double>::infinity();  // angle undefined
      continue;
    }
    // Unsigned angle between the two segments, robust for small and large angles.
    const double dphi = std::fabs(std::atan2(ax * by - ay * bx, ax * bx + ay * by));
    kappa[i] = dphi / len_a;
  }
  return kappa;
}

std::vector<double> cumulative_arc_length(const ffrs::Path& path) {
  std::vector<double> s(path.size(), 0.0);
  for (std::size_t i = 1; i < path.size(); ++i) {
    s[i] = s[i - 1] + std::hypot(path[i].x - path[i - 1].x, path[i].y - path[i - 1].y);
  }
  return s;
}

}  // namespace ffrs::io
