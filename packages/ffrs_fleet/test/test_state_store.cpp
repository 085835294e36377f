// State store: round trip bit for bit, missing, corrupt and truncated files.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "ffrs_fleet/state_store.hpp"

namespace ff = ffrs::fleet;

namespace {

std::string temp_path(const std::string& name) {
  return ::testing::TempDir() + "ffrs_state_" + std::to_string(::getpid()) + "_" + name;
}

ff::PublishedPlan sample_plan() {
  ff::PublishedPlan p;
  p.mission_id = "fire drill 7";
  p.current = false;
  p.sec = 1'700'000'000;
  p.nanosec = 123'456'789;
  for (int i = 0; i < 5; ++i) {
    p.shooter.push_back({0.1 * i, std::sqrt(2.0) * i, 1.0 / 3.0 + i});
    p.hose.push_back({-0.7 * i, 1e-9 * i, -std::acos(-1.0) / (i + 1)});
  }
  p.rollback = {{1, 2, 3}, {4, 5, 6}};
  p.laid_hose = {{0.123456789012345, 9.87654321, 0}};
  p.hose_start_delay = 2.0 / 7.0;
  p.schedule = {{0.0, 0.0, 0.0, 10.0}, {0.1, 0.1 / 3.0, 0.05, 9.95}};
  p.plan_ms = 123.456;
  p.shooter_length = 170.25;
  p.hose_route_length = 160.5;
  p.rollback_length = 1.0 / 7.0;
  p.hose_used = 250.125;
  p.time_to_water = 345.0 / 7.0;
  p.has_fire = true;
  p.fire = {{170.5, 70.25}, 6.0, 40000.0 / 3.0, -2.0 / 3.0, 4.5};
  p.robot_zone_radius = std::sqrt(300.0);
  p.hose_zone_radius = std::sqrt(500.0);
  p.has_shooting_pose = true;
  p.shooting_pose = p.shooter.back();
  p.summary = "chosen (150.0, 60.0, 20 deg): 30.2 m from the edge; 12 qualified\nbest time";
  p.candidates = {{{150.0, 60.0, 0.35}, 0}, {{1.0 / 3.0, -2.5, -3.0}, 2}, {{7, 8, 9}, 11}};
  return p;
}

void expect_same_path(const ffrs::Path& a, const ffrs::Path& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].x, b[i].x);
    EXPECT_EQ(a[i].y, b[i].y);
    EXPECT_EQ(a[i].yaw, b[i].yaw);
  }
}

std::string read_all(const std::string& path) {
  std::ifstream f(path);
  std::ostringstream os;
  os << f.rdbuf();
  return os.str();
}

void write_all(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::trunc);
  f << text;
}

}  // namespace

TEST(StateStore, RoundTripIsBitForBit) {
  const std::string path = temp_path("round_trip");
  const ff::PublishedPlan p = sample_plan();
  std::string err;
  ASSERT_TRUE(ff::save_published_plan(path, p, &err)) << err;
  const auto q = ff::load_published_plan(path, &err);
  ASSERT_TRUE(q) << err;
  EXPECT_EQ(q->mission_id, p.mission_id);
  EXPECT_EQ(q->current, p.current);
  EXPECT_EQ(q->sec, p.sec);
  EXPECT_EQ(q->nanosec, p.nanosec);
  expect_same_path(q->shooter, p.shooter);
  expect_same_path(q->hose, p.hose);
  expect_same_path(q->rollback, p.rollback);
  expect_same_path(q->laid_hose, p.laid_hose);
  EXPECT_EQ(q->hose_start_delay, p.hose_start_delay);
  ASSERT_EQ(q->schedule.size(), p.schedule.size());
  for (std::size_t i = 0; i < p.schedule.size(); ++i) {
    EXPECT_EQ(q->schedule[i].t, p.schedule[i].t);
    EXPECT_EQ(q->schedule[i].s_shooter, p.schedule[i].s_shooter);
    EXPECT_EQ(q->schedule[i].s_hose, p.schedule[i].s_hose);
    EXPECT_EQ(q->schedule[i].gap, p.schedule[i].gap);
  }
  EXPECT_EQ(q->plan_ms, p.plan_ms);
  EXPECT_EQ(q->shooter_length, p.shooter_length);
  EXPECT_EQ(q->hose_route_length, p.hose_route_length);
  EXPECT_EQ(q->rollback_length, p.rollback_length);
  EXPECT_EQ(q->hose_used, p.hose_used);
  EXPECT_EQ(q->time_to_water, p.time_to_water);
  EXPECT_TRUE(q->has_fire);
  EXPECT_EQ(q->fire.center.x, p.fire.center.x);
  EXPECT_EQ(q->fire.center.y, p.fire.center.y);
  EXPECT_EQ(q->fire.radius, p.fire.radius);
  EXPECT_EQ(q->fire.heat_release_rate, p.fire.heat_release_rate);
  EXPECT_EQ(q->fire.wind_direction, p.fire.wind_direction);
  EXPECT_EQ(q->fire.wind_speed, p.fire.wind_speed);
  EXPECT_EQ(q->robot_zone_radius, p.robot_zone_radius);
  EXPECT_EQ(q->hose_zone_radius, p.hose_zone_radius);
  EXPECT_TRUE(q->has_shooting_pose);
  EXPECT_EQ(q->shooting_pose.x, p.shooting_pose.x);
  EXPECT_EQ(q->shooting_pose.y, p.shooting_pose.y);
  EXPECT_EQ(q->shooting_pose.yaw, p.shooting_pose.yaw);
  // The summary is kept on one line.
  EXPECT_EQ(q->summary,
            "chosen (150.0, 60.0, 20 deg): 30.2 m from the edge; 12 qualified best time");
  ASSERT_EQ(q->candidates.size(), p.candidates.size());
  for (std::size_t i = 0; i < p.candidates.size(); ++i) {
    EXPECT_EQ(q->candidates[i].pose.x, p.candidates[i].pose.x);
    EXPECT_EQ(q->candidates[i].pose.y, p.candidates[i].pose.y);
    EXPECT_EQ(q->candidates[i].pose.yaw, p.candidates[i].pose.yaw);
    EXPECT_EQ(q->candidates[i].verdict, p.candidates[i].verdict);
  }
  // Saving again replaces the file (no temporary left behind).
  ASSERT_TRUE(ff::save_published_plan(path, p, &err)) << err;
  EXPECT_NE(::access((path + ".tmp").c_str(), F_OK), 0);
  std::remove(path.c_str());
}

TEST(StateStore, MissingFileIsAnError) {
  std::string err;
  EXPECT_FALSE(ff::load_published_plan(temp_path("does_not_exist"), &err));
  EXPECT_NE(err.find("cannot be read"), std::string::npos) << err;
}

TEST(StateStore, EveryTruncationIsACleanError) {
  const std::string path = temp_path("truncated");
  std::string err;
  ASSERT_TRUE(ff::save_published_plan(path, sample_plan(), &err)) << err;
  const std::string full = read_all(path);
  // Cut the file at every line end and in the middle of every line: never a plan, never a crash.
  for (std::size_t cut = 0; cut + 4 < full.size(); cut += 7) {
    write_all(path, full.substr(0, cut));
    err.clear();
    EXPECT_FALSE(ff::load_published_plan(path, &err)) << "cut at " << cut;
    EXPECT_NE(err.find("state file '" + path + "'"), std::string::npos) << err;
  }
  write_all(path, full.substr(0, full.size() - 4));  // without "end\n"
  EXPECT_FALSE(ff::load_published_plan(path, &err));
  EXPECT_NE(err.find("truncated"), std::string::npos) << err;
  std::remove(path.c_str());
}

TEST(StateStore, CorruptFilesAreCleanErrors) {
  const std::string path = temp_path("corrupt");
  std::string err;
  ASSERT_TRUE(ff::save_published_plan(path, sample_plan(), &err)) << err;
  const std::string full = read_all(path);
  struct Case {
    std::string from, to, says;
  };
  const Case cases[] = {
      {"ffrs_coordinator_state 2", "ffrs_coordinator_state 9", "not an ffrs coordinator state"},
      {"time_to_water ", "time_to_water inf ", "bad time_to_water line"},
      {"fire 1 ", "fire 2 ", "bad fire line"},
      {"fire 1 ", "fire 1 x ", "bad fire line"},
      {"shooting_pose 1", "shooting_pose 0 1", "bad summary line"},
      {"summary 74", "summary 99999999", "bad summary line"},
      {"summary 74", "summary 75", "truncated summary"},
      {"candidates 3", "candidates 4", "bad candidate"},
      {" 11\nend", " 12\nend", "bad candidate"},
      {"mission fire drill 7", "mision fire drill 7", "no mission line"},
      {"figures ", "figures nan ", "bad figures line"},
      {"path shooter 5", "path shooter 18446744073709551615", "bad header of path shooter"},
      {"path hose 5", "path rollback 5", "bad header of path hose"},
      {"path rollback 2", "path rollback 3", "bad"},
      {"schedule ", "schedule x ", "bad schedule header"},
  };
  for (const Case& c : cases) {
    std::string text = full;
    const auto at = text.find(c.from);
    ASSERT_NE(at, std::string::npos) << c.from;
    text.replace(at, c.from.size(), c.to);
    write_all(path, text);
    err.clear();
    EXPECT_FALSE(ff::load_published_plan(path, &err)) << c.to;
    EXPECT_NE(err.find(c.says), std::string::npos) << c.to << ": " << err;
  }
  {  // a position far off any map: its cell index would not fit an int
    std::string text = full;
    const std::string head = "path shooter 5\n";
    const auto at = text.find(head);
    ASSERT_NE(at, std::string::npos);
    const auto x = at + head.size();
    text.replace(x, text.find(' ', x) - x, "1e300");
    write_all(path, text);
    err.clear();
    EXPECT_FALSE(ff::load_published_plan(path, &err));
    EXPECT_NE(err.find("bad pose in path shooter"), std::string::npos) << err;
  }
  write_all(path, std::string("\0\x01\x02garbage", 10));
  EXPECT_FALSE(ff::load_published_plan(path, &err));
  std::remove(path.c_str());
}

TEST(StateStore, VersionOneFilesReadAsPlansWithoutAFire) {
  const std::string path = temp_path("version1");
  std::string err;
  ASSERT_TRUE(ff::save_published_plan(path, sample_plan(), &err)) << err;
  std::string text = read_all(path);
  // A version 1 file: the old magic, no lines between the schedule and "end".
  text.replace(0, std::string("ffrs_coordinator_state 2").size(), "ffrs_coordinator_state 1");
  const auto from = text.find("time_to_water ");
  const auto to = text.find("end\n", from);
  ASSERT_NE(from, std::string::npos);
  ASSERT_NE(to, std::string::npos);
  text.erase(from, to - from);
  write_all(path, text);
  const auto q = ff::load_published_plan(path, &err);
  ASSERT_TRUE(q) << err;
  EXPECT_EQ(q->mission_id, "fire drill 7");
  EXPECT_EQ(q->shooter.size(), 5u);
  EXPECT_FALSE(q->has_fire);
  EXPECT_FALSE(q->has_shooting_pose);
  EXPECT_TRUE(q->candidates.empty());
  EXPECT_EQ(q->time_to_water, 0.0);
  std::remove(path.c_str());
}

TEST(StateStore, PlanWithoutFireRoundTrips) {
  const std::string path = temp_path("no_fire");
  ff::PublishedPlan p = sample_plan();
  p.has_fire = false;
  p.has_shooting_pose = false;
  p.summary.clear();
  p.candidates.clear();
  std::string err;
  ASSERT_TRUE(ff::save_published_plan(path, p, &err)) << err;
  const auto q = ff::load_published_plan(path, &err);
  ASSERT_TRUE(q) << err;
  EXPECT_FALSE(q->has_fire);
  EXPECT_FALSE(q->has_shooting_pose);
  EXPECT_TRUE(q->summary.empty());
  EXPECT_TRUE(q->candidates.empty());
  EXPECT_EQ(q->time_to_water, p.time_to_water);
  std::remove(path.c_str());
}

TEST(StateStore, PublishedPlanOfAFireMission) {
  using ffrs::coordinator::CandidateVerdict;
  ffrs::coordinator::MissionPlan plan;
  plan.mission_id = "f";
  plan.state = ffrs::coordinator::MissionState::kPlanned;
  plan.shooter_route = {{0, 0, 0}, {1, 0, 0.25}};
  plan.mission_time = 321.5;
  ffrs::coordinator::FireReport fr;
  fr.fire = {{20, 5}, 3, 1000, 0.5, 2};
  fr.robot_zone_radius = 14;
  fr.hose_zone_radius = 18;
  fr.summary = "chosen because\nfastest";
  fr.candidates.resize(3);
  fr.candidates[0].pose = {1, 0, 0.25};
  fr.candidates[0].verdict = CandidateVerdict::kChosen;
  fr.candidates[1].verdict = CandidateVerdict::kLineOfSight;
  fr.candidates[2].verdict = CandidateVerdict::kMissionFailed;
  fr.chosen = 0;
  plan.fire = fr;
  ff::PublishedPlan p = ff::published_plan_of(plan);
  EXPECT_EQ(p.time_to_water, 321.5);
  EXPECT_TRUE(p.has_fire);
  EXPECT_EQ(p.fire.center.x, 20);
  EXPECT_EQ(p.robot_zone_radius, 14);
  EXPECT_EQ(p.hose_zone_radius, 18);
  EXPECT_EQ(p.summary, "chosen because fastest");
  ASSERT_TRUE(p.has_shooting_pose);
  EXPECT_EQ(p.shooting_pose.x, 1);
  EXPECT_EQ(p.shooting_pose.yaw, 0.25);
  ASSERT_EQ(p.candidates.size(), 3u);
  EXPECT_EQ(p.candidates[1].verdict, 8);
  EXPECT_EQ(p.candidates[2].verdict, 11);
  // A rejected fire mission carries the fire and the candidates, but no shooting pose.
  plan.state = ffrs::coordinator::MissionState::kRejected;
  p = ff::published_plan_of(plan);
  EXPECT_TRUE(p.has_fire);
  EXPECT_FALSE(p.has_shooting_pose);
  EXPECT_EQ(p.candidates.size(), 3u);
}

TEST(StateStore, PublishedPlanOfAPlannedMission) {
  ffrs::coordinator::MissionPlan plan;
  plan.mission_id = "m";
  plan.shooter_route = {{0, 0, 0}, {1, 0, 0}};
  plan.laid_hose.points = {{2, 0, 0}};
  plan.schedule.hose_start_delay = 1.5;
  plan.schedule.samples = {{0, 0, 0, 9}};
  plan.timing.total_ms = 42;
  plan.hose_used = 100;
  const ff::PublishedPlan p = ff::published_plan_of(plan, 5, 6);
  EXPECT_EQ(p.mission_id, "m");
  EXPECT_EQ(p.sec, 5);
  EXPECT_EQ(p.nanosec, 6u);
  EXPECT_EQ(p.shooter.size(), 2u);
  EXPECT_EQ(p.laid_hose.size(), 1u);
  EXPECT_EQ(p.hose_start_delay, 1.5);
  EXPECT_EQ(p.schedule.size(), 1u);
  EXPECT_EQ(p.plan_ms, 42);
  EXPECT_EQ(p.hose_used, 100);
}

namespace {

std::vector<ff::MissionRecord> sample_ledger() {
  using S = ffrs::coordinator::MissionState;
  return {{"m1", S::kSuperseded, true, "superseded by mission m 2"},
          {"m 2", S::kPlanned, true, ""},
          {"m3\nwith newline", S::kPlanning, false, "a reason\nover two lines"},
          {"m4", S::kRejected, false, "hose too short by 12.5 m"}};
}

}  // namespace

TEST(MissionLedger, RoundTrip) {
  const std::string path = temp_path("ledger_rt");
  std::string err;
  ASSERT_TRUE(ff::save_mission_ledger(path, sample_ledger(), &err)) << err;
  const auto back = ff::load_mission_ledger(path, &err);
  ASSERT_TRUE(back) << err;
  const auto want = sample_ledger();
  ASSERT_EQ(back->size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) {
    EXPECT_EQ((*back)[i].id, want[i].id);
    EXPECT_EQ((*back)[i].state, want[i].state);
    EXPECT_EQ((*back)[i].planned, want[i].planned);
  }
  EXPECT_EQ((*back)[0].reason, "superseded by mission m 2");
  EXPECT_EQ((*back)[2].reason, "a reason over two lines");  // kept on one line
  std::remove(path.c_str());
}

TEST(MissionLedger, TruncatedAndCorruptFilesAreCleanErrors) {
  const std::string path = temp_path("ledger_bad");
  std::string err;
  ASSERT_TRUE(ff::save_mission_ledger(path, sample_ledger(), &err)) << err;
  std::ifstream in(path, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  int refused = 0;
  for (std::size_t cut = 0; cut + 1 < text.size(); cut += 3) {
    std::ofstream(path, std::ios::binary) << text.substr(0, cut);
    err.clear();
    const auto r = ff::load_mission_ledger(path, &err);
    EXPECT_FALSE(r) << "a file cut at byte " << cut << " was read";
    refused += !r && err.find(path) != std::string::npos;
  }
  EXPECT_GT(refused, 10);
  for (const std::string& bad : std::vector<std::string>{
           "ffrs_coordinator_missions 2\nend\n", "ffrs_coordinator_missions 1\n9 0 2 0\nm1\nend\n",
           "ffrs_coordinator_missions 1\n2 1 -4 0\nm1\nend\n",
           "ffrs_coordinator_missions 1\n2 1 999999 0\nm1\nend\n",
           "ffrs_coordinator_missions 1\n2 1 2 0\nm1Xend\n", std::string("\0\1\2garbage", 10)}) {
    std::ofstream(path, std::ios::binary) << bad;
    err.clear();
    EXPECT_FALSE(ff::load_mission_ledger(path, &err)) << bad;
    EXPECT_NE(err.find("mission ledger"), std::string::npos) << err;
  }
  EXPECT_FALSE(ff::load_mission_ledger(temp_path("no_such_ledger"), &err));
  std::remove(path.c_str());
}

TEST(StateStoreV3, SeveralPairsWithRevisionsAndRequestsRoundTripBitForBit) {
  const std::string path = temp_path("v3");
  ff::PublishedPlan a = sample_plan();
  a.pair_id = "alpha";
  a.revision = 3;
  a.revision_reason = "map update: the shooter's route blocked at (10.0, 20.0)\nsecond line";
  a.has_request = true;
  a.request.shooter_pose = {1.0 / 3.0, 2.5, -0.25};
  a.request.hose_pose = {1.0, -2.0 / 7.0, 3.0};
  a.request.target = {100.0, 50.0, 0.5};
  a.request.water_source = {35.0, 10.0};
  a.request.water_source_has_heading = true;
  a.request.water_source_yaw = -1.0 / 3.0;
  a.request.hose_length = 280.0;
  a.request.gap_min = 9.0;
  a.request.gap_max = 21.0;
  a.request.shooter_speed = 1.25;
  a.request.hose_speed = 0.75;
  ff::PublishedPlan b = sample_plan();
  b.mission_id = "second";
  b.has_fire = false;
  b.pair_id = "bravo";
  b.revision = 1;
  std::string err;
  ASSERT_TRUE(ff::save_state(path, {a, b}, &err)) << err;
  const auto q = ff::load_state(path, &err);
  ASSERT_TRUE(q) << err;
  ASSERT_EQ(q->size(), 2u);
  const ff::PublishedPlan& qa = (*q)[0];
  EXPECT_EQ(qa.pair_id, "alpha");
  EXPECT_EQ(qa.revision, 3u);
  EXPECT_EQ(qa.revision_reason,
            "map update: the shooter's route blocked at (10.0, 20.0) second line");
  EXPECT_TRUE(qa.has_request);
  EXPECT_EQ(qa.request.mission_id, a.mission_id);
  EXPECT_EQ(qa.request.shooter_pose.x, a.request.shooter_pose.x);
  EXPECT_EQ(qa.request.hose_pose.y, a.request.hose_pose.y);
  EXPECT_EQ(qa.request.target.yaw, a.request.target.yaw);
  EXPECT_TRUE(qa.request.water_source_has_heading);
  EXPECT_EQ(qa.request.water_source_yaw, a.request.water_source_yaw);
  EXPECT_EQ(qa.request.hose_speed, 0.75);
  ASSERT_TRUE(qa.request.fire);  // a fire mission's request gets its fire back
  EXPECT_EQ(qa.request.fire->radius, a.fire.radius);
  expect_same_path(qa.shooter, a.shooter);
  expect_same_path(qa.laid_hose, a.laid_hose);
  EXPECT_EQ((*q)[1].pair_id, "bravo");
  EXPECT_EQ((*q)[1].mission_id, "second");
  EXPECT_FALSE((*q)[1].has_request);
  EXPECT_FALSE((*q)[1].request.fire);
  // Truncated anywhere: refused with a reason.
  const std::string text = read_all(path);
  for (std::size_t cut = 0; cut + 1 < text.size(); cut += 97) {
    write_all(path, text.substr(0, cut));
    EXPECT_FALSE(ff::load_state(path, &err)) << "cut at " << cut;
  }
  // A version 2 file reads as one plan without a pair.
  ASSERT_TRUE(ff::save_published_plan(path, sample_plan(), &err)) << err;
  const auto v2 = ff::load_state(path, &err);
  ASSERT_TRUE(v2) << err;
  ASSERT_EQ(v2->size(), 1u);
  EXPECT_EQ((*v2)[0].pair_id, "");
  EXPECT_EQ((*v2)[0].mission_id, "fire drill 7");
  std::remove(path.c_str());
}
