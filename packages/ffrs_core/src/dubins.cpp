#include "ffrs_core/dubins.hpp"

#include <algorithm>
#include <cmath>

namespace ffrs {

Pose2D propagate(const Pose2D& p, double kappa, double s) {
  if (std::abs(kappa * s) < 1e-9) {
    return {p.x + s * std::cos(p.yaw), p.y + s * std::sin(p.yaw), p.yaw};
  }
  const double th = p.yaw + kappa * s;
  return {p.x + (std::sin(th) - std::sin(p.yaw)) / kappa,
          p.y - (std::cos(th) - std::cos(p.yaw)) / kappa, normalize_angle(th)};
}

std::array<ArcSegment, 3> DubinsPath::segments() const {
  // Curvature sign per letter: L = +1, S = 0, R = -1.
  static constexpr int kSigns[6][3] = {{1, 0, 1},  {-1, 0, -1}, {1, 0, -1},
                                       {-1, 0, 1}, {-1, 1, -1}, {1, -1, 1}};
  const int* sg = kSigns[static_cast<int>(word)];
  std::array<ArcSegment, 3> out{};
  for (int k = 0; k < 3; ++k) out[k] = {sg[k] / radius, lengths[k]};
  return out;
}

namespace {

// Normalised Dubins problem: start at the origin heading alpha, goal at (d, 0) heading beta,
// unit turning radius. Each function returns false when the word is infeasible.
struct Norm {
  double d, sa, ca, sb, cb, cab;
};

bool lsl(const Norm& n, double alpha, double beta, double* t, double* p, double* q) {
  double p2 = 2 + n.d * n.d - 2 * n.cab + 2 * n.d * (n.sa - n.sb);
  if (p2 < -1e-10) return false;
  if (p2 < 0) p2 = 0;
  *p = std::sqrt(p2);
  if (*p < 1e-6) {  // the two circles coincide: one left arc
    *t = mod2pi(beta - alpha);
    *q = 0.0;
    return true;
  }
  const double tmp = std::atan2(n.cb - n.ca, n.d + n.sa - n.sb);
  *t = mod2pi(-alpha + tmp);
  *q = mod2pi(beta - tmp);
  return true;
}
bool rsr(const Norm& n, double alpha, double beta, double* t, double* p, double* q) {
  double p2 = 2 + n.d * n.d - 2 * n.cab + 2 * n.d * (n.sb - n.sa);
  if (p2 < -1e-10) return false;
  if (p2 < 0) p2 = 0;
  *p = std::sqrt(p2);
  if (*p < 1e-6) {  // the two circles coincide: one right arc
    *t = mod2pi(alpha - beta);
    *q = 0.0;
    return true;
  }
  const double tmp = std::atan2(n.ca - n.cb, n.d - n.sa + n.sb);
  *t = mod2pi(alpha - tmp);
  *q = mod2pi(-beta + tmp);
  return true;
}
bool lsr(const Norm& n, double alpha, double beta, double* t, double* p, double* q) {
  double p2 = -2 + n.d * n.d + 2 * n.cab + 2 * n.d * (n.sa + n.sb);
  if (p2 < -1e-10) return false;
  if (p2 < 0) p2 = 0;
  *p = std::sqrt(p2);
  const double tmp = std::atan2(-n.ca - n.cb, n.d + n.sa + n.sb) - std::atan2(-2.0, *p);
  *t = mod2pi(-alpha + tmp);
  *q = mod2pi(-beta + tmp);
  return true;
}
bool rsl(const Norm& n, double alpha, double beta, double* t, double* p, double* q) {
  double p2 = -2 + n.d * n.d + 2 * n.cab - 2 * n.d * (n.sa + n.sb);
  if (p2 < -1e-10) return false;
  if (p2 < 0) p2 = 0;
  *p = std::sqrt(p2);
  const double tmp = std::atan2(n.ca + n.cb, n.d - n.sa - n.sb) - std::atan2(2.0, *p);
  *t = mod2pi(alpha - tmp);
  *q = mod2pi(beta - tmp);
  return true;
}
bool rlr(const Norm& n, double alpha, double beta, double* t, double* p, double* q) {
  const double tmp = (6 - n.d * n.d + 2 * n.cab + 2 * n.d * (n.sa - n.sb)) / 8;
  if (std::abs(tmp) > 1) return false;
  *p = mod2pi(kTwoPi - std::acos(tmp));
  *t = mod2pi(alpha - std::atan2(n.ca - n.cb, n.d - n.sa + n.sb) + *p / 2);
  *q = mod2pi(alpha - beta - *t + *p);
  return true;
}
bool lrl(const Norm& n, double alpha, double beta, double* t, double* p, double* q) {
  const double tmp = (6 - n.d * n.d + 2 * n.cab + 2 * n.d * (n.sb - n.sa)) / 8;
  if (std::abs(tmp) > 1) return false;
  *p = mod2pi(kTwoPi - std::acos(tmp));
  *t = mod2pi(-alpha - std::atan2(n.ca - n.cb, n.d + n.sa - n.sb) + *p / 2);
  *q = mod2pi(beta - alpha - *t + *p);
  return true;
}

// Rounding can turn a zero-length arc into a full turn (mod2pi(-1e-17) = 2 pi): snap it back.
inline double snap(double a) { return a > kTwoPi - 1e-9 ? 0.0 : a; }

using WordFn = bool (*)(const Norm&, double, double, double*, double*, double*);
constexpr WordFn kWords[6] = {lsl, rsr, lsr, rsl, rlr, lrl};

bool normalise(const Pose2D& a, const Pose2D& b, double radius, Norm* n, double* alpha,
               double* beta) {
  if (!is_finite(a) || !is_finite(b) || !std::isfinite(radius) || radius <= 0) return false;
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double phi = std::atan2(dy, dx);
  n->d = std::hypot(dx, dy) / radius;
  *alpha = mod2pi(a.yaw - phi);
  *beta = mod2pi(b.yaw - phi);
  n->sa = std::sin(*alpha);
  n->ca = std::cos(*alpha);
  n->sb = std::sin(*beta);
  n->cb = std::cos(*beta);
  n->cab = n->ca * n->cb + n->sa * n->sb;  // cos(alpha - beta)
  return true;
}

}  // namespace

int dubins_all(const Pose2D& a, const Pose2D& b, double radius, std::array<DubinsPath, 6>* out) {
  Norm n{};
  double alpha = 0, beta = 0;
  if (!normalise(a, b, radius, &n, &alpha, &beta)) return 0;
  int count = 0;
  for (int w = 0; w < 6; ++w) {
    double t, p, q;
    if (!kWords[w](n, alpha, beta, &t, &p, &q)) continue;
    t = snap(t);
    q = snap(q);
    DubinsPath& d = (*out)[count++];
    d.word = static_cast<DubinsWord>(w);
    d.lengths = {t * radius, p * radius, q * radius};
    d.radius = radius;
    d.valid = true;
  }
  std::sort(out->begin(), out->begin() + count,
            [](const DubinsPath& x, const DubinsPath& y) { return x.length() < y.length(); });
  return count;
}

DubinsPath dubins_shortest(const Pose2D& a, const Pose2D& b, double radius) {
  std::array<DubinsPath, 6> all{};
  const int n = dubins_all(a, b, radius, &all);
  return n > 0 ? all[0] : DubinsPath{};
}

double dubins_distance_reference(const Pose2D& a, const Pose2D& b, double radius) {
  Norm n{};
  double alpha = 0, beta = 0;
  if (!normalise(a, b, radius, &n, &alpha, &beta)) return 0.0;
  double best = 1e300;
  for (int w = 0; w < 6; ++w) {
    double t, p, q;
    if (kWords[w](n, alpha, beta, &t, &p, &q)) best = std::min(best, snap(t) + p + snap(q));
  }
  return best * radius;
}

double dubins_distance(const Pose2D& a, const Pose2D& b, double radius) {
  if (!is_finite(a) || !is_finite(b) || !std::isfinite(radius) || radius <= 0) return 0.0;
  return dubins_distance(a, std::cos(a.yaw), std::sin(a.yaw), b, std::cos(b.yaw), std::sin(b.yaw),
                         radius);
}

double dubins_distance(const Pose2D& a, double cos_a, double sin_a, const Pose2D& b, double cos_b,
                       double sin_b, double radius) {
  // The words of dubins_distance_reference() with the trigonometry done by rotations: the
  // normalised headings alpha, beta from the given cos and sin, and the two arcs of LSL and RSR
  // from which side of the tangent the arc ends lie (their sum is beta - alpha or that plus a
  // full turn), so that only LSR and RSL need one atan2 each. Near a boundary of those tests
  // (an arc of about 0 or 2 pi, where the reference snaps) the reference decides.
  constexpr double kEdge = 1e-9;
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double dist = std::hypot(dx, dy);
  double cphi = 1.0, sphi = 0.0;  // direction a -> b (the reference's atan2(0, 0) = 0)
  if (dist > 0.0) {
    cphi = dx / dist;
    sphi = dy / dist;
  }
  const double d = dist / radius;
  const double ca = cos_a * cphi + sin_a * sphi, sa = sin_a * cphi - cos_a * sphi;
  const double cb = cos_b * cphi + sin_b * sphi, sb = sin_b * cphi - cos_b * sphi;
  const double cab = ca * cb + sa * sb;
  const double m = mod2pi(b.yaw - a.yaw);  // beta - alpha
  // Non-finite input or radius (the reference answers 0) and headings about equal go there.
  if (!(radius > 0.0) || !std::isfinite(d) || !std::isfinite(m) || (m > 0.0 && m < kEdge) ||
      m > kTwoPi - kEdge)
    return dubins_distance_reference(a, b, radius);
  const double m_r = m > 0.0 ? kTwoPi - m : 0.0;  // alpha - beta
  double best = 1e300;
  // A word of two same-direction arcs around a straight of length p [radius units]: the arcs
  // add up to `turn` (the heading change in their direction) when the tangent's direction lies
  // between the two headings, where both signed sines s1, s2 (times p) are positive, else
  // to a full turn more. False when a sine is about 0 (the reference decides).
  auto same_turn = [&](double p, double s1, double s2, double turn) {
    if (p < 1e-6) {  // the two circles coincide: one arc
      best = std::min(best, turn + p);
      return true;
    }
    if (std::abs(s1) < kEdge * p || std::abs(s2) < kEdge * p) return false;
    const bool in = turn <= kPi ? (s1 > 0 && s2 > 0) : !(s1 < 0 && s2 < 0);
    best = std::min(best, p + turn + (in ? 0.0 : kTwoPi));
    return true;
  };
  // LSL: left arc alpha -> theta, straight, left arc theta -> beta; (vx, vy) points along the
  // straight and has length p: sines of theta - alpha and beta - theta.
  double p2 = 2 + d * d - 2 * cab + 2 * d * (sa - sb);
  if (p2 >= -1e-10) {
    const double vx = d + sa - sb, vy = cb - ca;
    if (!same_turn(std::sqrt(std::max(p2, 0.0)), ca * vy - sa * vx, vx * sb - vy * cb, m))
      return dubins_distance_reference(a, b, radius);
  }
  // RSR: the mirror image, right arcs: sines of alpha - theta and theta - beta.
  p2 = 2 + d * d - 2 * cab + 2 * d * (sb - sa);
  if (p2 >= -1e-10) {
    const double vx = d - sa + sb, vy = ca - cb;
    if (!same_turn(std::sqrt(std::max(p2, 0.0)), vx * sa - vy * ca, cb * vy - sb * vx, m_r))
      return dubins_distance_reference(a, b, radius);
  }
  // LSR: t = angle(w1) - angle(w2) - alpha as the angle of one product, q = t - (beta - alpha).
  p2 = -2 + d * d + 2 * cab + 2 * d * (sa + sb);
  if (p2 >= -1e-10) {
    const double p = std::sqrt(std::max(p2, 0.0));
    const double w1x = d + sa + sb, w1y = -ca - cb;  // w2 = (p, -2)
    const double z1x = w1x * p - 2.0 * w1y, z1y = w1y * p + 2.0 * w1x;
    const double t = mod2pi(std::atan2(z1y * ca - z1x * sa, z1x * ca + z1y * sa));
    double q = t - m;
    if (q < 0.0) q += kTwoPi;
    best = std::min(best, snap(t) + p + snap(q));
  }
  // RSL: t = alpha - (angle(w1) - angle(w2)), q = t + (beta - alpha).
  p2 = -2 + d * d + 2 * cab - 2 * d * (sa + sb);
  if (p2 >= -1e-10) {
    const double p = std::sqrt(std::max(p2, 0.0));
    const double w1x = d - sa - sb, w1y = ca + cb;  // w2 = (p, 2)
    const double z1x = w1x * p + 2.0 * w1y, z1y = 2.0 * w1x - w1y * p;
    const double t = mod2pi(std::atan2(ca * z1y + sa * z1x, ca * z1x - sa * z1y));
    double q = t + m;
    if (q >= kTwoPi) q -= kTwoPi;
    best = std::min(best, snap(t) + p + snap(q));
  }
  // RLR and LRL exist only near the goal (d < 6.5): the reference's closed forms.
  const double rlr = (6 - d * d + 2 * cab + 2 * d * (sa - sb)) / 8;
  const double lrl = (6 - d * d + 2 * cab + 2 * d * (sb - sa)) / 8;
  if (std::abs(rlr) <= 1 || std::abs(lrl) <= 1) {
    Norm n{};
    double alpha = 0, beta = 0;
    normalise(a, b, radius, &n, &alpha, &beta);
    for (const WordFn w : {kWords[4], kWords[5]}) {
      double t, p, q;
      if (w(n, alpha, beta, &t, &p, &q)) best = std::min(best, snap(t) + p + snap(q));
    }
  }
  return best * radius;
}

}  // namespace ffrs
