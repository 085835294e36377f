#include "ffrs_coordinator/schedule.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "ffrs_coordinator/geometry.hpp"

namespace ffrs::coordinator {

namespace {

constexpr double kEps = 1e-9;

struct SimResult {
  Schedule schedule;
  bool early_contact = false;  // footprints met before the follower joined
};

SimResult simulate(const Path& lead, const std::vector<double>& lead_s, const Path& follow,
                   const std::vector<double>& follow_s, double sj, double lj,
                   const Footprint& lead_fp, const Footprint& follow_fp, const ScheduleParams& p,
                   double delay) {
  SimResult out;
  Schedule& sc = out.schedule;
  sc.dt = p.dt;
  sc.hose_start_delay = delay;
  const double ls = lead_s.back(), lh = follow_s.back();
  // Generous step limit: both routes at their speeds, the delay, and waiting for each other.
  const double t_max = delay + 3.0 * (ls / p.shooter_speed + lh / p.hose_speed) + 60.0;
  const long max_steps = static_cast<long>(std::ceil(t_max / p.dt)) + 10;
  double a = 0.0, b = 0.0;  // leader, follower arc length
  std::size_t ha = 0, hb = 0;
  sc.min_gap = std::numeric_limits<double>::infinity();
  sc.max_gap = -std::numeric_limits<double>::infinity();
  sc.min_separation = std::numeric_limits<double>::infinity();
  bool lead_done = false, follow_done = false, seen_join = false;
  for (long k = 0;; ++k) {
    const double t = k * p.dt;
    ScheduleSample smp;
    smp.t = t;
    smp.s_shooter = a;
    smp.s_hose = b;
    smp.gap = a - (sj + b - lj);
    smp.joined = b >= lj - kEps;
    sc.samples.push_back(smp);
    if (smp.joined) {
      if (!seen_join) sc.join_time = t;
      seen_join = true;
      sc.min_gap = std::min(sc.min_gap, smp.gap);
      sc.max_gap = std::max(sc.max_gap, smp.gap);
    }
    const Pose2D pa = pose_at(lead, lead_s, a, &ha);
    const Pose2D pb = pose_at(follow, follow_s, b, &hb);
    const double sep = rect_separation(footprint_rect(lead_fp, pa), footprint_rect(follow_fp, pb));
    sc.min_separation = std::min(sc.min_separation, sep);
    if (sep < p.robot_clearance) {
      std::ostringstream os;
      os.precision(3);
      os << "the robots' footprints come within " << std::max(sep, 0.0) << " m (limit "
         << p.robot_clearance << " m) at t = " << t << " s (shooter at s = " << a
         << " m, hose robot at s = " << b << " m)";
      sc.reason = os.str();
      out.early_contact = !smp.joined;
      return out;
    }
    if (!lead_done && a >= ls - kEps) {
      lead_done = true;
      sc.shooter_arrival = t;
    }
    if (!follow_done && b >= lh - kEps) {
      follow_done = true;
      sc.hose_arrival = t;
    }
    if (lead_done && follow_done) break;
    if (k >= max_steps) {
      sc.reason = "the schedule does not terminate (the robots wait for each other)";
      return out;
    }
    // Leader: its speed, capped by the largest gap.
    const double r_eff = sj + std::max(0.0, b - lj);
    double a1 = std::min({ls, a + p.shooter_speed * p.dt, r_eff + p.gap_max});
    a1 = std::max(a1, a);
    if (!lead_done && a1 - a < 0.5 * p.shooter_speed * p.dt) sc.shooter_wait += p.dt;
    // Follower: stands still during its delay, then its speed, capped by the smallest gap.
    double b1 = b;
    if (t + kEps >= delay) {
      b1 = std::min({lh, b + p.hose_speed * p.dt, lj + a1 - p.gap_min - sj});
      b1 = std::max(b1, b);
      if (!follow_done && b1 - b < 0.5 * p.hose_speed * p.dt) sc.hose_wait += p.dt;
    }
    a = a1;
    b = b1;
  }
  if (!seen_join) {
    sc.reason = "the hose robot never joins the shooter's route";
    return out;
  }
  sc.ok = true;
  return out;
}

}  // namespace

Schedule build_schedule(const Path& shooter_route, const Path& hose_route, double join_route_s,
                        double join_hose_s, const Footprint& shooter, const Footprint& hose,
                        const ScheduleParams& p) {
  Schedule bad;
  auto fail = [&bad](const std::string& why) {
    bad.reason = why;
    return bad;
  };
  if (shooter_route.size() < 2 || hose_route.size() < 2)
    return fail("a route has fewer than 2 points");
  if (!(p.dt > 0 && std::isfinite(p.dt))) return fail("dt must be > 0 s");
  if (!(p.shooter_speed > 0 && p.hose_speed > 0 && std::isfinite(p.shooter_speed) &&
        std::isfinite(p.hose_speed)))
    return fail("speeds must be finite and > 0 m/s");
  if (!(p.gap_min > 0 && p.gap_max > p.gap_min && std::isfinite(p.gap_max)))
    return fail("the gap limits must satisfy 0 < gap_min < gap_max");
  if (!(p.delay_step > 0) || p.max_delay_increments < 0)
    return fail("delay_step must be > 0 s, max_delay_increments >= 0");
  const std::vector<double> ls = arc_lengths(shooter_route), lh = arc_lengths(hose_route);
  if (!(join_hose_s > 0 && join_hose_s <= lh.back() + kEps))
    return fail("the junction must lie on the hose robot's route, after its start");
  if (!(join_route_s >= 0 && join_route_s <= ls.back() + kEps))
    return fail("the junction must lie on the shooter's route");
  const double end_gap = ls.back() - (join_route_s + lh.back() - join_hose_s);
  if (end_gap < p.gap_min - 1e-6 || end_gap > p.gap_max + 1e-6) {
    std::ostringstream os;
    os << "the routes end " << end_gap << " m apart along the route, outside [" << p.gap_min << ", "
       << p.gap_max << "] m";
    return fail(os.str());
  }
  // Start delay: the follower reaches the junction when the leader is join_gap_target past it.
  const double target = std::clamp(p.join_gap_target, p.gap_min, p.gap_max);
  double delay =
      std::max(0.0, (join_route_s + target) / p.shooter_speed - join_hose_s / p.hose_speed);
  delay = std::ceil(delay / p.dt - 1e-9) * p.dt;
  SimResult r;
  for (int inc = 0; inc <= p.max_delay_increments; ++inc) {
    r = simulate(shooter_route, ls, hose_route, lh, join_route_s, join_hose_s, shooter, hose, p,
                 delay);
    if (r.schedule.ok || !r.early_contact) break;
    delay += p.delay_step;
  }
  if (r.schedule.ok) {
    std::string err;
    if (!verify_schedule(r.schedule, p.gap_min, p.gap_max, &err)) {
      r.schedule.ok = false;
      r.schedule.reason = "schedule check failed: " + err;
    }
  }
  return r.schedule;
}

bool verify_schedule(const Schedule& sc, double gap_min, double gap_max, std::string* error) {
  auto fail = [error](const std::string& why) {
    if (error) *error = why;
    return false;
  };
  if (sc.samples.empty()) return fail("no samples");
  for (std::size_t i = 0; i < sc.samples.size(); ++i) {
    const ScheduleSample& s = sc.samples[i];
    if (i > 0) {
      const ScheduleSample& q = sc.samples[i - 1];
      if (!(s.t > q.t)) return fail("time does not increase at sample " + std::to_string(i));
      if (s.s_shooter < q.s_shooter - kEps || s.s_hose < q.s_hose - kEps)
        return fail("a robot moves backwards at sample " + std::to_string(i));
    }
    if (s.joined && (s.gap < gap_min - kEps || s.gap > gap_max + kEps)) {
      std::ostringstream os;
      os << "gap " << s.gap << " m at t = " << s.t << " s is outside [" << gap_min << ", "
         << gap_max << "] m";
      return fail(os.str());
    }
  }
  return true;
}

}  // namespace ffrs::coordinator
