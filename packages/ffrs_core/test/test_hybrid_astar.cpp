#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <queue>

#include "ffrs_core/clearance_cost.hpp"
#include "ffrs_core/hybrid_astar.hpp"
#include "test_util.hpp"

namespace ffrs {
namespace {

using Clock = std::chrono::steady_clock;

struct Fixture {
  std::shared_ptr<const MapContext> ctx;
  std::shared_ptr<const CollisionChecker> checker;
  std::unique_ptr<HybridAStar> search;
  explicit Fixture(GridMap g, double kappa = 0.19, SearchParams sp = {}) {
    ctx = test::make_context(std::move(g));
    checker = std::make_shared<CollisionChecker>(ctx, Footprint{}, 0.1);
    search = std::make_unique<HybridAStar>(ctx, checker, sp, kappa, 0.1,
                                           std::make_shared<ObstacleHeuristic>(ctx, 0.8));
  }
};

Pose2D end_of(const Pose2D& s, const std::vector<ArcSegment>& segs) {
  Pose2D q = s;
  for (const auto& g : segs) q = propagate(q, g.kappa, g.length);
  return q;
}

// The 2-D heuristic on blocks of map cells (fine maps): distances close to the map cells' own,
// and "unreachable" only where the map cells say so too.
TEST(ObstacleHeuristic, BlocksOnFineMapsKeepDistancesAndUnreachability) {
  // 60 m x 40 m at 0.25 m; a 1 m wall at x = 30 m from y = 0 to 30 m, open above.
  auto open_ctx = test::make_context(test::make_grid(240, 160, 0.25, {{120, 123, 0, 119}}));
  ObstacleHeuristic cells(open_ctx, 0.8), blocks(open_ctx, 0.8, 1.0);
  EXPECT_DOUBLE_EQ(cells.cell_size(), 0.25);
  EXPECT_DOUBLE_EQ(blocks.cell_size(), 1.0);
  const Point2 goal{50, 5}, start{10, 5};
  cells.reset(goal, start);
  blocks.reset(goal, start);
  // Around the wall's end: about 66 m, not the 40 m of the straight line.
  const double hc = cells.cost(start.x, start.y), hb = blocks.cost(start.x, start.y);
  EXPECT_GT(hc, 60.0);
  EXPECT_NEAR(hb, hc, 3.0);
  for (const Point2 q : {Point2{20, 20}, Point2{29, 35}, Point2{40, 25}, Point2{55, 38}}) {
    const double a = cells.cost(q.x, q.y), b = blocks.cost(q.x, q.y);
    ASSERT_TRUE(std::isfinite(a) && std::isfinite(b)) << q.x << " " << q.y;
    EXPECT_NEAR(b, a, 3.0) << q.x << " " << q.y;
  }
  EXPECT_LT(blocks.settled() * 8, cells.settled());  // far fewer cells settled
  // The wall closed but for a 0.5 m slot, too narrow for the clearance: unreachable both ways.
  auto slot_ctx =
      test::make_context(test::make_grid(240, 160, 0.25, {{121, 124, 0, 79}, {121, 124, 82, 159}}));
  ObstacleHeuristic slot_cells(slot_ctx, 0.8), slot_blocks(slot_ctx, 0.8, 1.0);
  slot_cells.reset(goal, start);
  slot_blocks.reset(goal, start);
  EXPECT_FALSE(std::isfinite(slot_cells.cost(start.x, start.y)));
  EXPECT_FALSE(std::isfinite(slot_blocks.cost(start.x, start.y)));
  // Same side as the goal: finite.
  EXPECT_TRUE(std::isfinite(slot_blocks.cost(45.0, 30.0)));
  // The only way through is a 2 m tunnel whose two traversable rows (79 and 80) lie in two
  // different blocks: blocks with any traversable cell still connect it.
  auto tunnel_ctx =
      test::make_context(test::make_grid(240, 160, 0.25, {{100, 140, 0, 75}, {100, 140, 84, 159}}));
  ObstacleHeuristic tunnel_cells(tunnel_ctx, 0.8), tunnel_blocks(tunnel_ctx, 0.8, 1.0);
  tunnel_cells.reset(goal, start);
  tunnel_blocks.reset(goal, start);
  const double tc = tunnel_cells.cost(start.x, start.y);
  ASSERT_TRUE(std::isfinite(tc));
  EXPECT_NEAR(tunnel_blocks.cost(start.x, start.y), tc, 3.0);
}

// The lazy 2-D heuristic against a plain Dijkstra over the same grid and step costs (the
// clearance penalty, its end zones, a search without it), written independently: every cell's
// value, over several goals on one instance (the end zones of one query must not stay in the
// next).
TEST(ObstacleHeuristic, EqualsAPlainDijkstraWithTheClearanceCostAndItsEndZones) {
  // 70 m x 50 m at 1 m with scattered blocks.
  std::vector<std::array<int, 4>> blocks;
  std::uint32_t seed = 7;
  auto next = [&seed](int n) {
    seed = seed * 1664525u + 1013904223u;
    return static_cast<int>((seed >> 8) % static_cast<std::uint32_t>(n));
  };
  for (int b = 0; b < 25; ++b) {
    const int i = next(66), j = next(46);
    blocks.push_back({i, i + next(4), j, j + next(4)});
  }
  auto ctx = test::make_context(test::make_grid(70, 50, 1.0, blocks));
  const double clearance = 0.8, desired = 1.5, weight = 3.0, lateral = 1.0, zone = 4.0;
  ObstacleHeuristic h(ctx, clearance);
  h.set_clearance_cost(desired, weight, lateral, zone, 0.5, 10.0);
  const auto trav = ctx->traversability(clearance);
  const int w = 70, n = 70 * 50;
  auto reference = [&](Point2 goal, Point2 start, bool charged) {
    std::vector<double> pen(n, 0.0);
    for (int k = 0; k < n; ++k) {
      const double x = k % w + 0.5, y = k / w + 0.5;
      const bool zoned =
          std::hypot(x - start.x, y - start.y) < zone || std::hypot(x - goal.x, y - goal.y) < zone;
      const double c = std::max(0.0, ctx->distance.distance(k % w, k / w) - lateral);
      if (charged && !zoned)
        pen[k] = static_cast<float>(clearance_penalty(c, desired, weight, 0.5, 10.0));
    }
    std::vector<double> dist(n, std::numeric_limits<double>::infinity());
    using Entry = std::pair<double, int>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
    const int g = static_cast<int>(goal.y) * w + static_cast<int>(goal.x);
    dist[g] = 0.0;
    open.push({0.0, g});
    while (!open.empty()) {
      const auto [d, k] = open.top();
      open.pop();
      if (d > dist[k]) continue;
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) {
          const int i = k % w + di, j = k / w + dj;
          if ((di == 0 && dj == 0) || i < 0 || j < 0 || i >= w || j >= 50) continue;
          const int m = j * w + i;
          if (!trav->pass[m]) continue;
          if (di != 0 && dj != 0 && (!trav->pass[(k / w) * w + i] || !trav->pass[j * w + k % w]))
            continue;
          const double step = std::hypot(di, dj) * (1.0 + 0.5 * (pen[k] + pen[m]));
          if (d + step < dist[m]) {
            dist[m] = d + step;
            open.push({dist[m], m});
          }
        }
    }
    return dist;
  };
  struct Query {
    Point2 goal, start;
    bool charged;
  };
  int compared = 0, finite = 0;
  for (const Query& q :
       {Query{{60.5, 40.5}, {5.5, 5.5}, true}, Query{{10.5, 45.5}, {65.5, 3.5}, true},
        Query{{35.5, 25.5}, {2.5, 30.5}, false}, Query{{60.5, 40.5}, {5.5, 5.5}, true}}) {
    if (!trav->pass[static_cast<int>(q.goal.y) * w + static_cast<int>(q.goal.x)]) continue;
    h.set_clearance_charged(q.charged);
    h.reset(q.goal, q.start);
    const std::vector<double> ref = reference(q.goal, q.start, q.charged);
    for (int k = 0; k < n; ++k) {
      if (!trav->pass[k]) continue;
      const double got = h.cost(k % w + 0.5, k / w + 0.5);
      ++compared;
      if (!std::isfinite(ref[k])) {
        EXPECT_FALSE(std::isfinite(got)) << k;
        continue;
      }
      ++finite;
      ASSERT_NEAR(got, ref[k], 1e-4 * ref[k] + 1e-4) << "cell " << k << " goal " << q.goal.x;
    }
  }
  EXPECT_GT(compared, 4 * 2000);
  EXPECT_GT(finite, 4 * 2000);
}

TEST(HybridAStar, ReachesExactGoalWithBoundedCurvatureForwardOnly) {
  // A wall with a gap forces a detour.
  Fixture f(test::make_grid(80, 60, 1.0, {{38, 41, 0, 40}}));
  const Pose2D s{10, 10, 0}, g{70, 10, -kPi / 2};
  const auto r = f.search->search(s, g, Clock::now() + std::chrono::seconds(5));
  ASSERT_EQ(r.status, SearchStatus::kOk) << r.reason;
  const Pose2D e = end_of(s, r.segments);
  EXPECT_NEAR(e.x, g.x, 1e-6);
  EXPECT_NEAR(e.y, g.y, 1e-6);
  EXPECT_NEAR(std::abs(normalize_angle(e.yaw - g.yaw)), 0.0, 1e-6);
  for (const auto& sg : r.segments) {
    EXPECT_LE(std::abs(sg.kappa), 0.19 + 1e-9);
    EXPECT_GE(sg.length, 0.0);  // forward only
  }
  // The path really goes around the wall: every sampled pose is collision-free.
  const Path p = sample_segments(s, r.segments, static_cast<int>(r.length / 0.1));
  for (const auto& q : p) ASSERT_TRUE(f.checker->pose_free(q));
  double max_y = 0;
  for (const auto& q : p) max_y = std::max(max_y, q.y);
  EXPECT_GT(max_y, 41.0 + 1.0);  // over the wall, with the half width
  EXPECT_GT(r.length, 85.0);
}

TEST(HybridAStar, PrimitivesFollowTheConfiguredRadius) {
  // A larger turning radius gives a longer path for the same U-turn.
  const GridMap g = test::make_grid(120, 80, 1.0);
  Fixture tight(g, 0.2), wide(g, 0.08);
  const Pose2D s{30, 40, 0}, goal{30, 60, kPi};
  const auto a = tight.search->search(s, goal, Clock::now() + std::chrono::seconds(5));
  const auto b = wide.search->search(s, goal, Clock::now() + std::chrono::seconds(5));
  ASSERT_EQ(a.status, SearchStatus::kOk);
  ASSERT_EQ(b.status, SearchStatus::kOk);
  for (const auto& sg : b.segments) EXPECT_LE(std::abs(sg.kappa), 0.08 + 1e-9);
  EXPECT_GT(b.length, a.length);
}

TEST(HybridAStar, EnclosedStartIsNoPath) {
  // The start sits in a closed box.
  Fixture f(test::make_grid(60, 60, 1.0,
                            {{5, 25, 5, 5}, {5, 25, 25, 25}, {5, 5, 5, 25}, {25, 25, 5, 25}}));
  const auto r = f.search->search({15, 15, 0}, {45, 45, 0}, Clock::now() + std::chrono::seconds(5));
  EXPECT_EQ(r.status, SearchStatus::kNoPath);
  EXPECT_FALSE(r.reason.empty());
}

TEST(HybridAStar, GoalFacingAWallAtItsBackIsNoPathQuickly) {
  // Goal 1.2 m in front of a wall, facing away from it: no forward path can arrive.
  SearchParams sp;
  sp.enclosure_check_after = 50;
  Fixture f(test::make_grid(80, 60, 1.0, {{0, 79, 0, 1}}), 0.19, sp);
  const auto r =
      f.search->search({40, 40, 0}, {40, 3.3, kPi / 2}, Clock::now() + std::chrono::seconds(5));
  EXPECT_EQ(r.status, SearchStatus::kNoPath);
  EXPECT_NE(r.reason.find("enclosed"), std::string::npos) << r.reason;
  EXPECT_LT(r.expansions, 100u);  // found by the enclosure check, not by flooding the map
}

// 400 m x 400 m with a wall along the bottom; the goal's back is 1.2 m from it (unreachable).
GridMap wall_at_bottom() { return test::make_grid(400, 400, 1.0, {{0, 399, 0, 1}}); }
constexpr Pose2D kFarStart{200, 200, 0};
constexpr Pose2D kGoalBackToWall{200, 3.3, kPi / 2};

TEST(HybridAStar, TimeBudgetIsHonoured) {
  SearchParams sp;
  sp.enclosure_check_after = 0;
  sp.backward_after = 0;
  Fixture f(wall_at_bottom(), 0.19, sp);
  const auto r =
      f.search->search(kFarStart, kGoalBackToWall, Clock::now() + std::chrono::milliseconds(50));
  EXPECT_EQ(r.status, SearchStatus::kTimeout);
}

TEST(HybridAStar, ClosedBackwardReachabilityEndsTheSearchAtOnce) {
  // The same unreachable goal (its back 1.2 m from a wall) with the enclosure check off: the
  // backward reachability at the search margin finds the goal's few predecessors, none of them
  // reached, and ends the search long before the budget instead of flooding 400 m x 400 m.
  SearchParams sp;
  sp.enclosure_check_after = 0;
  sp.backward_after = 50;
  Fixture f(wall_at_bottom(), 0.19, sp);
  const auto r =
      f.search->search(kFarStart, kGoalBackToWall, Clock::now() + std::chrono::seconds(20));
  EXPECT_EQ(r.status, SearchStatus::kNoPath) << r.reason;
  EXPECT_NE(r.reason.find("search margin"), std::string::npos) << r.reason;
  EXPECT_LT(r.expansions, 100u);
  EXPECT_GT(r.backward_bins, 0u);
}

TEST(HybridAStar, OpenBackwardReachabilityKeepsTheSearchGoing) {
  // A reachable goal behind a wall: the backward set is not closed within its budget and the
  // search still finds the detour (nothing is pruned).
  SearchParams sp;
  sp.backward_after = 20;
  sp.backward_budget = 2000;
  Fixture f(test::make_grid(80, 60, 1.0, {{38, 41, 0, 40}}), 0.19, sp);
  const auto r =
      f.search->search({10, 10, 0}, {70, 10, -kPi / 2}, Clock::now() + std::chrono::seconds(5));
  ASSERT_EQ(r.status, SearchStatus::kOk) << r.reason;
  EXPECT_EQ(r.backward_bins, 2000u);
}

TEST(HybridAStar, ShortcutsShortenAGreedyPathAndKeepItExactAndFree) {
  // A greedy search (weight 3) around a wall: the Dubins shortcuts between its segment
  // boundaries shorten it, the shortened chain still ends exactly at the goal pose and every
  // pose along it is free.
  SearchParams sp;
  sp.heuristic_weight = 3.0;
  sp.max_heuristic_weight = 3.0;
  SearchParams off = sp;
  off.shortcut = false;
  const GridMap g = test::make_grid(80, 60, 1.0, {{38, 41, 0, 40}, {15, 18, 20, 59}});
  Fixture a(g, 0.19, sp), b(g, 0.19, off);
  const Pose2D s{8, 50, -kPi / 2}, goal{70, 10, -kPi / 2};
  const auto ra = a.search->search(s, goal, Clock::now() + std::chrono::seconds(5));
  const auto rb = b.search->search(s, goal, Clock::now() + std::chrono::seconds(5));
  ASSERT_EQ(ra.status, SearchStatus::kOk) << ra.reason;
  ASSERT_EQ(rb.status, SearchStatus::kOk) << rb.reason;
  EXPECT_LT(ra.length, rb.length - 0.5);
  const Pose2D e = end_of(s, ra.segments);
  EXPECT_NEAR(e.x, goal.x, 1e-6);
  EXPECT_NEAR(e.y, goal.y, 1e-6);
  EXPECT_NEAR(std::abs(normalize_angle(e.yaw - goal.yaw)), 0.0, 1e-6);
  for (const auto& sg : ra.segments) EXPECT_LE(std::abs(sg.kappa), 0.19 + 1e-9);
  const Path p = sample_segments(s, ra.segments, static_cast<int>(ra.length / 0.1));
  for (const auto& q : p) ASSERT_TRUE(a.checker->pose_free(q));
}

TEST(HybridAStar, ShortcutsUseTheSearchRadiusWhereGentleArcsDoNotFit) {
  // A turn-back in a pocket 17 m wide: a Dubins path at the search radius joins start and goal
  // without collision, none at twice that radius does (they swing into the pocket's end wall).
  // A greedy search with rare shots (weight 3, analytic_every 0.5 m) returns a longer chain;
  // the shortcut replaces it with the shortest free direct path, because the search radius is
  // tried after the gentle one.
  SearchParams sp;
  sp.analytic_every = 0.5;
  sp.heuristic_weight = 3.0;
  sp.max_heuristic_weight = 3.0;
  SearchParams off = sp;
  off.shortcut = false;
  const GridMap g = test::make_grid(40, 40, 1.0, {{17, 39, 0, 39}});
  Fixture a(g, 0.19, sp), b(g, 0.19, off);
  const Pose2D s{6, 10, 0}, goal{6, 22, kPi};
  auto free_word = [&](const DubinsPath& d) {
    const auto word = d.segments();
    const Path p =
        sample_segments(s, {word.begin(), word.end()}, static_cast<int>(d.length() / 0.05) + 1);
    for (const auto& q : p)
      if (!a.checker->pose_free(q)) return false;
    return true;
  };
  std::array<DubinsPath, 6> words{};
  int n = dubins_all(s, goal, 2.0 / 0.19, &words);
  ASSERT_GT(n, 0);
  for (int k = 0; k < n; ++k)
    EXPECT_FALSE(free_word(words[k])) << "gentle word " << k << " is free";
  n = dubins_all(s, goal, 1.0 / 0.19, &words);
  double direct = -1.0;
  for (int k = 0; k < n && direct < 0; ++k)
    if (free_word(words[k])) direct = words[k].length();
  ASSERT_GT(direct, 0.0) << "no direct path at the search radius";
  const auto ra = a.search->search(s, goal, Clock::now() + std::chrono::seconds(5));
  const auto rb = b.search->search(s, goal, Clock::now() + std::chrono::seconds(5));
  ASSERT_EQ(ra.status, SearchStatus::kOk) << ra.reason;
  ASSERT_EQ(rb.status, SearchStatus::kOk) << rb.reason;
  EXPECT_GT(rb.length, direct + 0.5);  // the premise: the search alone does not find it
  EXPECT_NEAR(ra.length, direct, 1e-6);
  const Pose2D e = end_of(s, ra.segments);
  EXPECT_NEAR(e.x, goal.x, 1e-6);
  EXPECT_NEAR(e.y, goal.y, 1e-6);
  EXPECT_NEAR(std::abs(normalize_angle(e.yaw - goal.yaw)), 0.0, 1e-6);
  const Path p = sample_segments(s, ra.segments, static_cast<int>(ra.length / 0.1));
  for (const auto& q : p) ASSERT_TRUE(a.checker->pose_free(q));
}

TEST(SampleSegments, EqualSpacingAndExactEnds) {
  const std::vector<ArcSegment> segs{{0.0, 3.0}, {0.2, 4.0}, {-0.1, 2.5}};
  const Pose2D s{1, 2, 0.3};
  const Path p = sample_segments(s, segs, 19);
  ASSERT_EQ(p.size(), 20u);
  const Pose2D e = end_of(s, segs);
  EXPECT_NEAR(p.back().x, e.x, 1e-9);
  EXPECT_NEAR(p.back().y, e.y, 1e-9);
  for (std::size_t i = 1; i < p.size(); ++i) {
    const double d = std::hypot(p[i].x - p[i - 1].x, p[i].y - p[i - 1].y);
    EXPECT_NEAR(d, 9.5 / 19, 0.01);
  }
}

}  // namespace
}  // namespace ffrs

namespace ffrs {
namespace {

TEST(HybridAStar, DisconnectedAreasAreRejectedWithoutFloodingTheMap) {
  // A 2 km x 1 km map; the start sits in a walled 30 m box. The verdict must not cost a flood
  // of the goal's (huge) free area.
  Fixture f(test::make_grid(
      2000, 1000, 1.0,
      {{100, 130, 100, 100}, {100, 130, 130, 130}, {100, 100, 100, 130}, {130, 130, 100, 130}}));
  const auto r =
      f.search->search({115, 115, 0}, {1500, 800, 0}, Clock::now() + std::chrono::seconds(5));
  EXPECT_EQ(r.status, SearchStatus::kNoPath);
  EXPECT_NE(r.reason.find("different free areas"), std::string::npos) << r.reason;
  EXPECT_LT(r.heuristic_cells, 1000u);  // no flood
}

}  // namespace
}  // namespace ffrs
