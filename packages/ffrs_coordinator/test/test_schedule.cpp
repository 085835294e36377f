// The following schedule on synthetic straight routes.

#include <gtest/gtest.h>

#include <cmath>

#include "ffrs_coordinator/geometry.hpp"
#include "ffrs_coordinator/schedule.hpp"

namespace fc = ffrs::coordinator;
using ffrs::Footprint;
using ffrs::Path;

namespace {

// Points every 0.5 m from (x0, y) to (x1, y), heading +x.
Path straight(double x0, double x1, double y = 0.0) {
  Path p;
  const int n = static_cast<int>(std::round((x1 - x0) / 0.5));
  for (int i = 0; i <= n; ++i) p.push_back({x0 + (x1 - x0) * i / n, y, 0.0});
  return p;
}

// Shooter route 0..100 m; hose robot 10 m behind the shooter's start on the same line, joining
// at the shooter's start (s_j = 0) and stopping `gap` behind the end.
struct Routes {
  Path lead = straight(0, 100);
  Path follow;
  double lj = 10.0;
  explicit Routes(double gap) { follow = straight(-10, 100 - gap); }
};

void expect_invariant(const fc::Schedule& sc, const fc::ScheduleParams& p, double ls = 100.0) {
  ASSERT_TRUE(sc.ok) << sc.reason;
  std::string err;
  EXPECT_TRUE(fc::verify_schedule(sc, p.gap_min, p.gap_max, &err)) << err;
  int joined = 0;
  for (const auto& s : sc.samples) {
    if (!s.joined) continue;
    ++joined;
    EXPECT_GE(s.gap, p.gap_min - 1e-9) << "t " << s.t;
    EXPECT_LE(s.gap, p.gap_max + 1e-9) << "t " << s.t;
  }
  EXPECT_GT(joined, 10);
  EXPECT_GE(sc.min_gap, p.gap_min - 1e-9);
  EXPECT_LE(sc.max_gap, p.gap_max + 1e-9);
  EXPECT_NEAR(sc.samples.back().s_shooter, ls, 1e-9);
}

}  // namespace

TEST(Schedule, EqualSpeedsDelayFollowerUntilTheGapOpens) {
  Routes s(10.0);
  fc::ScheduleParams p;
  p.gap_min = 8;
  p.gap_max = 25;
  p.join_gap_target = 10;
  const fc::Schedule sc =
      fc::build_schedule(s.lead, s.follow, 0.0, s.lj, Footprint{}, Footprint{}, p);
  expect_invariant(sc, p);
  // (0 + 10) / 1 - 10 / 1 = 0: the follower starts at once and keeps a 10 m gap... along the
  // line it is already 10 m behind, so the gap along the route is 10 m when it joins.
  EXPECT_NEAR(sc.hose_start_delay, 0.0, 1e-9);
  EXPECT_NEAR(sc.min_gap, 10.0, 1e-6);
  EXPECT_NEAR(sc.max_gap, 10.0, 1e-6);
  EXPECT_NEAR(sc.shooter_arrival, 100.0, 0.11);
  EXPECT_NEAR(sc.hose_arrival, 100.0, 0.11);
}

TEST(Schedule, FasterFollowerWaitsAtTheMinimumGap) {
  Routes s(8.5);
  fc::ScheduleParams p;
  p.gap_min = 8;
  p.gap_max = 25;
  p.shooter_speed = 0.5;
  p.hose_speed = 2.0;
  p.join_gap_target = 10;
  const fc::Schedule sc =
      fc::build_schedule(s.lead, s.follow, 0.0, s.lj, Footprint{}, Footprint{}, p);
  expect_invariant(sc, p);
  // Joins 10 m behind after a delay of 10 / 0.5 - 10 / 2 = 15 s, then closes to 8 m.
  EXPECT_NEAR(sc.hose_start_delay, 15.0, 1e-9);
  EXPECT_NEAR(sc.min_gap, 8.0, 1e-6);
  EXPECT_GT(sc.hose_wait, 10.0);
  EXPECT_NEAR(sc.shooter_wait, 0.0, 0.2);
  for (const auto& smp : sc.samples) {
    if (smp.t < sc.hose_start_delay - 1e-9) {
      EXPECT_DOUBLE_EQ(smp.s_hose, 0.0);
    }
  }
}

TEST(Schedule, SlowerFollowerMakesTheLeaderWaitAtTheMaximumGap) {
  Routes s(20.0);
  fc::ScheduleParams p;
  p.gap_min = 8;
  p.gap_max = 20;
  p.shooter_speed = 2.0;
  p.hose_speed = 0.5;
  p.join_gap_target = 10;
  const fc::Schedule sc =
      fc::build_schedule(s.lead, s.follow, 0.0, s.lj, Footprint{}, Footprint{}, p);
  expect_invariant(sc, p);
  EXPECT_NEAR(sc.max_gap, 20.0, 1e-6);
  EXPECT_GT(sc.shooter_wait, 50.0);
  EXPECT_NEAR(sc.hose_start_delay, 0.0, 1e-9);
}

TEST(Schedule, RejectsEndGapOutsideTheLimits) {
  Routes s(5.0);  // the follower's route ends 5 m behind the leader's end
  fc::ScheduleParams p;
  p.gap_min = 8;
  p.gap_max = 25;
  const fc::Schedule sc =
      fc::build_schedule(s.lead, s.follow, 0.0, s.lj, Footprint{}, Footprint{}, p);
  EXPECT_FALSE(sc.ok);
  EXPECT_NE(sc.reason.find("outside"), std::string::npos) << sc.reason;
}

TEST(Schedule, FollowerCrossingTheLeadersPathIsDelayedUntilClear) {
  // Leader along y = 0 from x = 0; the follower comes from the side (x = 20, y = -15 -> 0 at
  // x = 20 heading up, then along the route). Its join part crosses the route ahead of the
  // leader's start, where the leader passes early; the schedule must not let them meet.
  Path lead = straight(0, 120);
  Path follow;
  for (int i = 0; i <= 30; ++i) follow.push_back({20.0, -15.0 + 0.5 * i, ffrs::kPi / 2});
  // Junction at the leader's s = 20 m (x = 20), join length 15 m; then along the route.
  const double lj = 15.0;
  for (int i = 1; i <= 2 * 90; ++i) follow.push_back({20.0 + 0.5 * i, 0.0, 0.0});
  // (the right-angle corner is fine for the schedule, which checks no curvature)
  fc::ScheduleParams p;
  p.gap_min = 8;
  p.gap_max = 25;
  p.join_gap_target = 10;
  p.shooter_speed = 1.0;
  p.hose_speed = 3.0;
  const fc::Schedule sc = fc::build_schedule(lead, follow, 20.0, lj, Footprint{}, Footprint{}, p);
  expect_invariant(sc, p, 120.0);
  EXPECT_GE(sc.min_separation, p.robot_clearance);
  // Delay: (20 + 10) / 1 - 15 / 3 = 25 s.
  EXPECT_NEAR(sc.hose_start_delay, 25.0, 1e-9);
  // Independent footprint check at every sample.
  const auto sl = fc::arc_lengths(lead), sf = fc::arc_lengths(follow);
  for (const auto& smp : sc.samples) {
    const auto a = fc::footprint_rect(Footprint{}, fc::pose_at(lead, sl, smp.s_shooter));
    const auto b = fc::footprint_rect(Footprint{}, fc::pose_at(follow, sf, smp.s_hose));
    ASSERT_FALSE(fc::rects_overlap(a, b)) << "t " << smp.t;
  }
}

TEST(Schedule, BadInputIsRejected) {
  Routes s(10.0);
  fc::ScheduleParams p;
  p.gap_min = 10;
  p.gap_max = 8;
  EXPECT_FALSE(fc::build_schedule(s.lead, s.follow, 0.0, s.lj, Footprint{}, Footprint{}, p).ok);
  p = fc::ScheduleParams{};
  p.hose_speed = 0;
  EXPECT_FALSE(fc::build_schedule(s.lead, s.follow, 0.0, s.lj, Footprint{}, Footprint{}, p).ok);
  p = fc::ScheduleParams{};
  EXPECT_FALSE(fc::build_schedule(s.lead, s.follow, 0.0, 0.0, Footprint{}, Footprint{}, p).ok);
}

TEST(Schedule, VerifyCatchesABrokenGap) {
  Routes s(10.0);
  fc::ScheduleParams p;
  fc::Schedule sc = fc::build_schedule(s.lead, s.follow, 0.0, s.lj, Footprint{}, Footprint{}, p);
  ASSERT_TRUE(sc.ok) << sc.reason;
  std::string err;
  ASSERT_TRUE(fc::verify_schedule(sc, p.gap_min, p.gap_max, &err)) << err;
  auto bad = sc;
  for (auto& smp : bad.samples)
    if (smp.joined) {
      smp.gap = p.gap_min - 0.5;
      break;
    }
  EXPECT_FALSE(fc::verify_schedule(bad, p.gap_min, p.gap_max, &err));
  bad = sc;
  bad.samples[5].s_hose = -1.0;
  bad.samples[5].joined = false;
  EXPECT_FALSE(fc::verify_schedule(bad, p.gap_min, p.gap_max, &err));
}
