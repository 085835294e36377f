// The laid hose on synthetic rollback paths in an open field.

#include <gtest/gtest.h>

#include <cmath>

#include "ffrs_coordinator/geometry.hpp"
#include "ffrs_coordinator/hose.hpp"
#include "ffrs_io/curvature.hpp"

namespace fc = ffrs::coordinator;
using ffrs::Footprint;
using ffrs::GridMap;
using ffrs::kPi;
using ffrs::Path;
using ffrs::Point2;
using ffrs::Pose2D;

namespace {

GridMap field(int w, int h, std::vector<std::array<int, 4>> blocks = {}) {
  std::vector<std::uint8_t> cells(static_cast<std::size_t>(w) * h, 0);
  for (const auto& b : blocks)
    for (int j = b[2]; j <= b[3]; ++j)
      for (int i = b[0]; i <= b[1]; ++i) cells[static_cast<std::size_t>(j) * w + i] = 1;
  std::string err;
  return *GridMap::create(w, h, 1.0, {0, 0}, cells, &err);
}

// From `start` heading +x: `lead` m straight, a left half-turn of radius r (ds 0.5 m), then
// straight along -x for `back` m. Yaws are the direction of travel.
Path u_turn(Point2 start, double lead, double r, double back) {
  Path p;
  const double ds = 0.5;
  for (double s = 0; s < lead - 1e-9; s += ds) p.push_back({start.x + s, start.y, 0.0});
  const Point2 c{start.x + lead, start.y + r};
  const int n = static_cast<int>(std::ceil(kPi * r / ds));
  for (int i = 0; i <= n; ++i) {
    const double phi = -kPi / 2 + kPi * i / n;
    p.push_back({c.x + r * std::cos(phi), c.y + r * std::sin(phi), phi + kPi / 2});
  }
  const Point2 e{c.x, c.y + r};
  for (double s = ds; s <= back + 1e-9; s += ds) p.push_back({e.x - s, e.y, kPi});
  return p;
}

double max_bench_curvature(const Path& p) {
  double m = 0.0;
  for (double k : ffrs::io::discrete_curvature(p)) m = std::max(m, k);
  return m;
}

}  // namespace

TEST(Hose, CouplingIsTheCentreOfTheRearEdge) {
  Footprint f;
  const Point2 c = fc::coupling_point(f, {10, 20, kPi / 2});
  EXPECT_NEAR(c.x, 10.0, 1e-12);
  EXPECT_NEAR(c.y, 19.5, 1e-12);
}

// Independent checks of a laid hose: starts at the coupling, leaves backwards, ends at the
// track's end, pieces <= 0.5 m, bench curvature below the limit, the connection does not cross
// the track it joins, length = connection + rest of the track.
void expect_valid_hose(const fc::LaidHose& h, const Path& track, Point2 c, Point2 back) {
  ASSERT_TRUE(h.ok) << h.reason;
  ASSERT_GE(h.points.size(), 3u);
  EXPECT_NEAR(h.points.front().x, c.x, 1e-12);
  EXPECT_NEAR(h.points.front().y, c.y, 1e-12);
  EXPECT_DOUBLE_EQ(h.points.back().x, track.back().x);
  EXPECT_DOUBLE_EQ(h.points.back().y, track.back().y);
  const double dx = h.points[1].x - c.x, dy = h.points[1].y - c.y;
  EXPECT_GE((dx * back.x + dy * back.y) / std::hypot(dx, dy), -1e-9) << "leaves forwards";
  for (std::size_t i = 1; i < h.points.size(); ++i)
    EXPECT_LE(std::hypot(h.points[i].x - h.points[i - 1].x, h.points[i].y - h.points[i - 1].y),
              0.5 + 1e-9);
  EXPECT_LT(max_bench_curvature(h.points), 0.2);
  EXPECT_LT(h.max_menger, 0.2);
  EXPECT_EQ(h.points.size(), h.connection_points + track.size() - h.touchdown_index);
  for (std::size_t m = 0; m + 1 < h.connection_points; ++m) {
    const Point2 a{h.points[m].x, h.points[m].y}, b{h.points[m + 1].x, h.points[m + 1].y};
    for (std::size_t i = h.touchdown_index + 1; i + 1 < track.size(); ++i)
      ASSERT_FALSE(
          fc::segments_intersect(a, b, {track[i].x, track[i].y}, {track[i + 1].x, track[i + 1].y}))
          << "connection piece " << m << " crosses track segment " << i;
  }
  const auto s = fc::arc_lengths(track);
  EXPECT_NEAR(h.length, fc::path_length(h.points), 1e-9);
  EXPECT_NEAR(h.length, h.connection_length + s.back() - s[h.touchdown_index], 1e-9);
  EXPECT_NEAR(h.dragged, s[h.touchdown_index], 1e-12);
}

TEST(Hose, TautLineTouchesDownAtTheTangentOfATurnBehindTheShooter) {
  const GridMap map = field(100, 60);
  const Pose2D shooter{50, 30, 0};  // coupling at (49.5, 30)
  // The hose robot stands 10 m behind, turns left (r = 5.2 m) and drives back.
  const Path rollback = u_turn({40, 30}, 0.5, 5.2, 30.0);
  fc::HoseParams hp;
  hp.max_arc_turn = hp.max_arc_turn_wide = 0.0;  // taut line only
  const fc::LaidHose h = fc::lay_hose(shooter, Footprint{}, rollback, map, hp);
  expect_valid_hose(h, rollback, {49.5, 30}, {-1, 0});
  // At most a bend at one point (an arc shorter than one 0.5 m piece).
  EXPECT_LE(h.arc_turn / (0.9 * 0.2), 0.5 + 1e-9);
  // Tangent point of the line from the coupling on the circle centred (40.5, 35.2), travelled
  // counter-clockwise: (T - C) . (T - centre) = 0 on the side the robot travels.
  const Point2 c{49.5, 30}, o{40.5, 35.2};
  const double r = 5.2;
  const double R = std::hypot(c.x - o.x, c.y - o.y);
  const double alpha = std::atan2(c.y - o.y, c.x - o.x);
  const double phi = alpha + std::acos(r / R);
  const Point2 t{o.x + r * std::cos(phi), o.y + r * std::sin(phi)};
  const Point2 a = {rollback[h.touchdown_index].x, rollback[h.touchdown_index].y};
  EXPECT_LT(std::hypot(a.x - t.x, a.y - t.y), 1.0)
      << "touchdown (" << a.x << ", " << a.y << ") vs tangent (" << t.x << ", " << t.y << ")";
  EXPECT_NEAR(h.connection_length, std::hypot(a.x - c.x, a.y - c.y), 0.05);
}

TEST(Hose, ArcConnectionTouchesDownNoLaterThanTheTautLine) {
  const GridMap map = field(100, 60);
  const Path rollback = u_turn({40, 30}, 0.5, 5.2, 30.0);
  fc::HoseParams taut;
  taut.max_arc_turn = taut.max_arc_turn_wide = 0.0;
  const fc::LaidHose ht = fc::lay_hose({50, 30, 0}, Footprint{}, rollback, map, taut);
  const fc::LaidHose h = fc::lay_hose({50, 30, 0}, Footprint{}, rollback, map, fc::HoseParams{});
  expect_valid_hose(h, rollback, {49.5, 30}, {-1, 0});
  ASSERT_TRUE(ht.ok);
  EXPECT_LE(h.touchdown_index, ht.touchdown_index);
  EXPECT_LE(h.dragged, 15.0);
  EXPECT_LE(h.arc_turn, fc::HoseParams{}.max_arc_turn + 1e-12);
}

TEST(Hose, QuarterTurnDepartureNeedsTheArc) {
  // The robot turns left by 90 deg behind the shooter and drives away sideways: a taut line from
  // the coupling never becomes tangent to the straight track within reach, an arc does.
  const GridMap map = field(100, 80);
  Path track;
  const Point2 s0{40, 30};
  track.push_back({s0.x, s0.y, 0.0});
  const double r = 5.2;
  const int n = 17;
  for (int i = 1; i <= n; ++i) {
    const double phi = -kPi / 2 + (kPi / 2) * i / n;
    track.push_back({s0.x + r * std::cos(phi), s0.y + r + r * std::sin(phi), phi + kPi / 2});
  }
  for (int i = 1; i <= 80; ++i) track.push_back({s0.x + r, s0.y + r + 0.5 * i, kPi / 2});
  fc::HoseParams taut;
  taut.max_arc_turn = taut.max_arc_turn_wide = 0.0;
  EXPECT_FALSE(fc::lay_hose({50, 30, 0}, Footprint{}, track, map, taut).ok);
  const fc::LaidHose h = fc::lay_hose({50, 30, 0}, Footprint{}, track, map, fc::HoseParams{});
  expect_valid_hose(h, track, {49.5, 30}, {-1, 0});
  EXPECT_NE(h.arc_side, 0);
  EXPECT_GT(h.arc_turn, 0.05);
}

TEST(Hose, NaiveFoldAtTheStopPoseWouldBreakTheBendLimit) {
  // The polyline coupling -> stop pose -> rollback folds back by 180 deg; this is why the hose
  // is modelled as taut up to its touchdown point.
  const Path rollback = u_turn({40, 30}, 0.5, 5.2, 30.0);
  Path naive{{49.5, 30, kPi}};
  naive.insert(naive.end(), rollback.begin(), rollback.end());
  double mk = 0, mm = 0;
  fc::polyline_curvature(naive, &mk, &mm);
  EXPECT_GT(mk, 0.2);
}

TEST(Hose, WallBetweenCouplingAndTrackRejects) {
  // A wall just behind the shooter, across every line from the coupling to the track.
  const GridMap map = field(100, 60, {{47, 47, 20, 50}});
  const Path rollback = u_turn({40, 30}, 0.5, 5.2, 30.0);
  const fc::LaidHose h = fc::lay_hose({50, 30, 0}, Footprint{}, rollback, map, fc::HoseParams{});
  EXPECT_FALSE(h.ok);
  EXPECT_GT(h.rejected_collision, 0) << h.reason;
}

TEST(Hose, TurnAroundAheadOfTheShooterDragsTooMuchHose) {
  // The robot passes the shooter on its left, turns ahead of it and drives back past it: the
  // hose could only touch down on the return leg, after more than max_drag of track.
  const GridMap map = field(100, 60);
  const Path rollback = u_turn({40, 33}, 20.0, 5.2, 45.0);
  const fc::LaidHose h = fc::lay_hose({50, 30, 0}, Footprint{}, rollback, map, fc::HoseParams{});
  EXPECT_FALSE(h.ok);
  EXPECT_NE(h.reason.find("curvature <= 0.2"), std::string::npos) << h.reason;
  fc::HoseParams far;
  far.max_drag = 1000.0;
  const fc::LaidHose hf = fc::lay_hose({50, 30, 0}, Footprint{}, rollback, map, far);
  expect_valid_hose(hf, rollback, {49.5, 30}, {-1, 0});
  EXPECT_GT(hf.dragged, fc::HoseParams{}.max_drag);
}

TEST(Hose, StraightAwayBehindTheShooterIsAStraightHose) {
  // A track straight back along the shooter's axis (not a drivable rollback, but the geometry
  // is the limit case): the hose touches down at the first point.
  const GridMap map = field(100, 60);
  Path track;
  for (int i = 0; i <= 40; ++i) track.push_back({45.0 - 0.5 * i, 30.0, kPi});
  const fc::LaidHose h = fc::lay_hose({50, 30, 0}, Footprint{}, track, map, fc::HoseParams{});
  ASSERT_TRUE(h.ok) << h.reason;
  EXPECT_EQ(h.touchdown_index, 1u);
  EXPECT_NEAR(h.length, 49.5 - 25.0, 1e-9);
  EXPECT_NEAR(h.max_kappa, 0.0, 1e-6);
  expect_valid_hose(h, track, {49.5, 30}, {-1, 0});
}

TEST(Hose, SegmentsIntersect) {
  EXPECT_TRUE(fc::segments_intersect({0, 0}, {2, 2}, {0, 2}, {2, 0}));
  EXPECT_FALSE(fc::segments_intersect({0, 0}, {1, 1}, {0, 2}, {0.9, 1.1}));
  EXPECT_TRUE(fc::segments_intersect({0, 0}, {2, 0}, {1, 0}, {1, 3}));    // touching
  EXPECT_FALSE(fc::segments_intersect({0, 0}, {2, 0}, {3, 0}, {4, 0}));   // collinear apart
  EXPECT_TRUE(fc::segments_intersect({0, 0}, {2, 0}, {1.5, 0}, {4, 0}));  // collinear overlap
}

TEST(Hose, PolylineCurvatureOfAnArc) {
  Path arc;
  const double r = 5.0;
  for (int i = 0; i <= 20; ++i) {
    const double a = 0.1 * i;
    arc.push_back({r * std::sin(a), r - r * std::cos(a), a});
  }
  double mk = 0, mm = 0;
  ASSERT_TRUE(fc::polyline_curvature(arc, &mk, &mm));
  EXPECT_NEAR(mk, 0.1 / (2 * r * std::sin(0.05)), 1e-9);  // angle over the chord
  EXPECT_NEAR(mm, 1.0 / r, 1e-9);
  arc.push_back(arc.back());
  EXPECT_FALSE(fc::polyline_curvature(arc, &mk, &mm));
}

TEST(Hose, SelfCrossingIsDetected) {
  Path figure;  // two loops of a figure eight, crossing at the origin
  for (int i = 0; i <= 80; ++i) {
    const double t = 2 * kPi * i / 80;
    figure.push_back({10 * std::sin(t), 5 * std::sin(2 * t), 0});
  }
  std::size_t at = 0;
  EXPECT_TRUE(fc::polyline_self_intersects(figure, &at));
  EXPECT_GT(at, 2u);
  Path arc;
  for (int i = 0; i <= 60; ++i) arc.push_back({5 * std::cos(0.1 * i), 5 * std::sin(0.1 * i), 0});
  EXPECT_FALSE(fc::polyline_self_intersects(arc));  // 6 rad: almost a full circle, no crossing
}

TEST(Hose, TrackCrossingItselfGivesNoHoseThroughTheCrossing) {
  // After a U-turn behind the shooter the track loops back across its own return leg: every
  // touchdown before the crossing point would lay hose the robot then drives over.
  const GridMap map = field(120, 80);
  Path track = u_turn({40, 30}, 0.5, 5.2, 10.0);  // ends at (30.5, 40.4) heading -x
  const Pose2D e = track.back();
  // A left loop (radius 5.5) down and back across the return leg, then away along -y.
  const double r = 5.5;
  const Point2 o{e.x, e.y - r};
  for (int i = 1; i <= 60; ++i) {
    const double phi = kPi / 2 + 1.5 * kPi * i / 60;  // from the top, counter-clockwise
    track.push_back({o.x + r * std::cos(phi), o.y + r * std::sin(phi), phi + kPi / 2});
  }
  const Pose2D f = track.back();  // heading +y: straight on, through the return leg
  for (int i = 1; i <= 40; ++i) track.push_back({f.x, f.y + 0.5 * i, kPi / 2});
  ASSERT_TRUE(fc::polyline_self_intersects(track));
  fc::HoseParams hp;
  hp.max_drag = 1000.0;
  const fc::LaidHose h = fc::lay_hose({50, 30, 0}, Footprint{}, track, map, hp);
  // The early touchdown points (the tangent of the U-turn) were rejected for the crossing...
  EXPECT_TRUE(h.self_crossing) << h.reason;
  EXPECT_GT(h.rejected_crossing, 0);
  // ... and whatever was accepted does not cross itself.
  if (h.ok) {
    EXPECT_FALSE(fc::polyline_self_intersects(h.points));
  }
  // With the default drag limit no touchdown beyond the crossing is allowed.
  const fc::LaidHose d = fc::lay_hose({50, 30, 0}, Footprint{}, track, map, fc::HoseParams{});
  EXPECT_FALSE(d.ok);
  EXPECT_TRUE(d.self_crossing);
}

TEST(Hose, KinkInTheTrackIsRejected) {
  // A track straight back from behind the shooter with a 30 deg kink 60 m on: every touchdown
  // within the drag limit lays the hose over the kink (1.05 1/m), so there is no valid hose.
  const GridMap map = field(200, 100);
  Path track;
  for (int i = 0; i <= 120; ++i) track.push_back({45.0 - 0.5 * i, 50.0, kPi});
  const double turn = kPi / 6;
  for (int i = 1; i <= 40; ++i)
    track.push_back({-15.0 - 0.5 * i * std::cos(turn), 50.0 - 0.5 * i * std::sin(turn), kPi});
  const fc::LaidHose h = fc::lay_hose({50, 50, 0}, Footprint{}, track, map, fc::HoseParams{});
  EXPECT_FALSE(h.ok);
  EXPECT_GT(h.rejected_bend, 0) << h.reason;
  // Without the kink the same track gives a straight hose.
  track.resize(121);
  EXPECT_TRUE(fc::lay_hose({50, 50, 0}, Footprint{}, track, map, fc::HoseParams{}).ok);
}
