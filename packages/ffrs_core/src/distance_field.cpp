#include "ffrs_core/distance_field.hpp"

#include <cmath>
#include <limits>

namespace ffrs {
namespace {

constexpr double kInf = 1e20;

// 1-D squared distance transform of f over n samples (lower envelope of parabolas), writing the
// transformed values to d and the argmin sample to arg. v and z are scratch buffers.
void edt_1d(const double* f, int n, double* d, int* arg, int* v, double* z) {
  int k = 0;
  v[0] = 0;
  z[0] = -kInf;
  z[1] = kInf;
  for (int q = 1; q < n; ++q) {
    if (f[q] >= kInf) continue;
    if (f[v[k]] >= kInf) {  // envelope so far holds only an infinite parabola: replace it
      v[k] = q;
      continue;
    }
    double s;
    while (true) {
      s = ((f[q] + double(q) * q) - (f[v[k]] + double(v[k]) * v[k])) / (2.0 * q - 2.0 * v[k]);
      if (s <= z[k] && k > 0) {
        --k;
      } else {
        break;
      }
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = kInf;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    const double dq = double(q) - v[k];
    d[q] = f[v[k]] >= kInf ? kInf : dq * dq + f[v[k]];
    arg[q] = v[k];
  }
}

}  // namespace

DistanceField::DistanceField(const GridMap& map)
    : width_(map.width()), height_(map.height()), res_(map.resolution()), origin_(map.origin()) {
  const int pw = width_ + 2;
  const int ph = height_ + 2;
  const std::size_t pn = static_cast<std::size_t>(pw) * ph;
  std::vector<double> col(pn);  // after the column pass: squared distance along columns
  std::vector<std::int32_t> col_row(pn);
  const int m = std::max(pw, ph);
  std::vector<double> f(m), d(m), z(m + 1);
  std::vector<int> arg(m), v(m);
  // Column pass (along j) on the padded grid.
  for (int pi = 0; pi < pw; ++pi) {
    for (int pj = 0; pj < ph; ++pj) f[pj] = map.blocked(pi - 1, pj - 1) ? 0.0 : kInf;
    edt_1d(f.data(), ph, d.data(), arg.data(), v.data(), z.data());
    for (int pj = 0; pj < ph; ++pj) {
      col[static_cast<std::size_t>(pj) * pw + pi] = d[pj];
      col_row[static_cast<std::size_t>(pj) * pw + pi] = arg[pj];
    }
  }
  dist_.assign(static_cast<std::size_t>(width_) * height_, 0.0f);
  near_.assign(static_cast<std::size_t>(width_) * height_, 0);
  // Row pass (along i); keep only the interior cells.
  for (int pj = 1; pj <= height_; ++pj) {
    const std::size_t row = static_cast<std::size_t>(pj) * pw;
    for (int pi = 0; pi < pw; ++pi) f[pi] = col[row + pi];
    edt_1d(f.data(), pw, d.data(), arg.data(), v.data(), z.data());
    for (int pi = 1; pi <= width_; ++pi) {
      const std::size_t out = static_cast<std::size_t>(pj - 1) * width_ + (pi - 1);
      dist_[out] = static_cast<float>(std::sqrt(d[pi]) * res_);
      const int src_col = arg[pi];
      const int src_row = col_row[row + src_col];
      near_[out] = src_row * pw + src_col;
    }
  }
}

Point2 DistanceField::nearest_obstacle(int i, int j) const {
  const int pw = width_ + 2;
  const std::int32_t p = near_[static_cast<std::size_t>(j) * width_ + i];
  const int pi = p % pw;
  const int pj = p / pw;
  return {origin_.x + (pi - 1 + 0.5) * res_, origin_.y + (pj - 1 + 0.5) * res_};
}

}  // namespace ffrs
