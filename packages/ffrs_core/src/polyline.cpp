#include "ffrs_core/polyline.hpp"

#include <cmath>
#include <limits>

namespace ffrs {
namespace {

// One implementation for every point type with members x and y [m].
template <class P>
std::vector<double> curvature_of(const std::vector<P>& p) {
  const std::size_t n = p.size();
  std::vector<double> kappa(n, 0.0);
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double ax = p[i].x - p[i - 1].x, ay = p[i].y - p[i - 1].y;
    const double bx = p[i + 1].x - p[i].x, by = p[i + 1].y - p[i].y;
    const double len_a = std::hypot(ax, ay);
    if (len_a < kDegenerateSegment || std::hypot(bx, by) < kDegenerateSegment) {
      kappa[i] = std::numeric_limits<double>::infinity();  // angle undefined
      continue;
    }
    // Unsigned angle between the two segments, accurate for small and large angles.
    kappa[i] = std::atan2(std::fabs(ax * by - ay * bx), ax * bx + ay * by) / len_a;
  }
  return kappa;
}

template <class P>
std::vector<double> arc_length_of(const std::vector<P>& p) {
  std::vector<double> s(p.size(), 0.0);
  for (std::size_t i = 1; i < p.size(); ++i)
    s[i] = s[i - 1] + std::hypot(p[i].x - p[i - 1].x, p[i].y - p[i - 1].y);
  return s;
}

template <class P>
double length_of(const std::vector<P>& p) {
  double s = 0.0;
  for (std::size_t i = 1; i < p.size(); ++i)
    s += std::hypot(p[i].x - p[i - 1].x, p[i].y - p[i - 1].y);
  return s;
}

}  // namespace

std::vector<double> discrete_curvature(const std::vector<Point2>& x) { return curvature_of(x); }
std::vector<double> discrete_curvature(const Path& path) { return curvature_of(path); }
std::vector<double> menger_curvature(const Path& p) {
  const std::size_t n = p.size();
  std::vector<double> kappa(n, 0.0);
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double ax = p[i].x - p[i - 1].x, ay = p[i].y - p[i - 1].y;
    const double bx = p[i + 1].x - p[i].x, by = p[i + 1].y - p[i].y;
    const double la = std::hypot(ax, ay), lb = std::hypot(bx, by);
    const double lc = std::hypot(ax + bx, ay + by);
    kappa[i] = la < kDegenerateSegment || lb < kDegenerateSegment || lc <= 0.0
                   ? std::numeric_limits<double>::infinity()
                   : 2.0 * std::fabs(ax * by - ay * bx) / (la * lb * lc);
  }
  return kappa;
}

std::vector<double> cumulative_arc_length(const std::vector<Point2>& x) { return arc_length_of(x); }
std::vector<double> cumulative_arc_length(const Path& path) { return arc_length_of(path); }
double polyline_length(const std::vector<Point2>& x) { return length_of(x); }
double polyline_length(const Path& path) { return length_of(path); }

}  // namespace ffrs
