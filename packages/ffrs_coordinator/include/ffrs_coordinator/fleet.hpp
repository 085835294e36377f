/**
 * @file fleet.hpp
 * @brief Several water-shooting / hose-extension pairs on one site: assignment of pairs to
 *        fires, laid hoses as obstacles of the other pairs, robot progress along the routes,
 *        the is-the-path-still-valid check and the replanning of invalidated missions.
 *        DDS-free; the fleet coordinator component (ffrs_fleet) feeds it the map, the zones,
 *        the robots' poses and the missions.
 *
 * Obstacles between pairs: every route of pair P (both robots, the rollback, the laid hose) is
 * planned on the map with headquarters' zones AND, for every other pair Q with an active
 * mission, the cells within `hose_keepout` of Q's laid hose and the footprint of Q's shooter at
 * its shooting pose (inflated by `parked_inflation`) blocked. P's own hose is no obstacle for
 * P (its hose robot lays it). A mission that cannot be planned with these obstacles but can
 * without them is rejected naming the pair whose hose (or shooter) is in the way.
 *
 * Replanning: after a map update, a zone change, a new or replanned mission of another pair,
 * or a robot that left its route (deviation above `deviation_limit`), every active mission is
 * checked: the remaining part of each robot's route (from its tracked progress), the rollback
 * and the laid hose against that pair's blocked map. Only invalidated missions are planned
 * again, from the robots' current poses (a fire mission first at its shooting pose, then with
 * a new choice of the pose); every other mission keeps its routes bit for bit. A replan that
 * gives the same routes is not a new revision.
 */
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ffrs_coordinator/mission.hpp"
#include "ffrs_coordinator/mission_planner.hpp"
#include "ffrs_core/collision_checker.hpp"
#include "ffrs_core/zones.hpp"

namespace ffrs::coordinator {

/// @brief One shooter / hose-robot pair of the fleet.
struct PairSpec {
  std::string id;          ///< pair id, named by missions and statuses
  std::string shooter_id;  ///< water-shooting robot id (its topics: `<id>/pose`, `<id>/plan`)
  std::string hose_id;     ///< hose-extension robot id
  RobotModel shooter_robot{};
  RobotModel hose_robot{};
};

/// @brief How the fleet assigns pairs to fires.
enum class AssignObjective : std::uint8_t {
  kTotal,  ///< least sum of the times until water flows
  kWorst,  ///< least worst time until water flows (ties: least sum)
};

/// @brief Fleet parameters (configuration `fleet:`).
struct FleetParams {
  double hose_keepout = 0.3;      ///< [m] band around another pair's laid hose kept free
  double parked_inflation = 0.3;  ///< [m] around another pair's shooter at its shooting pose
  double deviation_limit = 2.0;   ///< [m] a robot farther than this from its route has left it
  AssignObjective objective = AssignObjective::kTotal;
};

/// @brief Checks the parameters; names the first bad one in `error`.
bool validate(const FleetParams& params, std::string* error);

/// @brief A robot's progress along a route.
struct RouteProgress {
  double s = 0.0;          ///< [m] arc length of the nearest route point (projection)
  double length = 0.0;     ///< [m] route length
  double deviation = 0.0;  ///< [m] distance of the rear axle from the route
};

/**
 * @brief Projects `pose` onto `route`: the nearest point on the segments that start within
 * [s_prev - 2 m, s_prev + 50 m] (the whole route when that is farther than `window_limit` [m]).
 * An empty route gives deviation = infinity.
 */
RouteProgress track_progress(const Path& route, const Pose2D& pose, double s_prev,
                             double window_limit = 5.0);

/// @brief What blocks the routes of one pair: other pairs' laid hoses and parked shooters.
struct FleetObstacles {
  struct Hose {
    std::string pair_id, mission_id;
    const Path* points = nullptr;  ///< [m] laid hose polyline
  };
  struct Parked {
    std::string pair_id, mission_id;
    Footprint footprint{};
    Pose2D pose{};  ///< [m, rad] the shooter's shooting pose
  };
  std::vector<Hose> hoses;
  std::vector<Parked> parked;
  bool empty() const { return hoses.empty() && parked.empty(); }
};

/**
 * @brief `map` with every cell within `hose_keepout` [m] of a hose (cell squares against the
 * polyline, conservatively: centre distance <= keepout + half the cell diagonal) and every cell
 * overlapping a parked footprint inflated by `parked_inflation` [m] blocked.
 */
std::optional<GridMap> with_fleet_obstacles(const GridMap& map, const FleetObstacles& obstacles,
                                            double hose_keepout, double parked_inflation,
                                            std::string* error);

/// @brief An active (planned) mission of one pair: what was published and how to plan it again.
struct ActiveMission {
  std::string mission_id;
  MissionRequest request;  ///< the request of the last plan (robot poses of that plan)
  Path shooter, hose, rollback, laid_hose;
  std::uint32_t revision = 1;   ///< 1 for the first plan, +1 per published replan
  std::string revision_reason;  ///< why the current revision was planned
  double time_to_water = 0.0;   ///< [s] of the current revision
  bool has_request = true;      ///< false: restored without its request, cannot be replanned
};

/// @brief The result of the is-the-path-still-valid check of one mission.
struct Validity {
  bool valid = true;
  std::string reason;  ///< which route is blocked where ("" when valid)
};

/**
 * @brief Checks the remaining shooter route (from arc length `s_shooter` [m]), hose robot route
 * (from `s_hose` [m]) and rollback (from `s_rollback` [m]) with their footprints, and the laid
 * hose (its points on free cells) on `ctx` (the pair's blocked map).
 */
Validity check_mission(const ActiveMission& m, const PairSpec& pair,
                       std::shared_ptr<const MapContext> ctx, double s_shooter, double s_hose,
                       double s_rollback = 0.0);

/**
 * @brief Assigns at most one pair to each fire: cost[f][p] is the time until water flows [s]
 * of fire f by pair p (infinity: not possible). Maximises the number of assigned fires, then
 * minimises the objective. Exhaustive up to 8 fires and 8 pairs, greedy (cheapest first)
 * beyond. Returns the pair index per fire, -1 when unassigned.
 */
std::vector<int> assign_pairs(const std::vector<std::vector<double>>& cost,
                              AssignObjective objective);

/// @brief The fleet: pairs, their active missions, robot tracks and planners.
class FleetPlanner {
 public:
  /// @brief `base.shooter_robot` / `hose_robot` are replaced by each pair's models.
  FleetPlanner(std::vector<PairSpec> pairs, MissionPlannerConfig base, FleetParams params);
  ~FleetPlanner();
  FleetPlanner(const FleetPlanner&) = delete;
  FleetPlanner& operator=(const FleetPlanner&) = delete;

  /// @brief The pairs, in configuration order (indexes of the other calls).
  const std::vector<PairSpec>& pairs() const { return pairs_; }
  /// @brief The fleet parameters given at construction.
  const FleetParams& params() const { return params_; }
  /// @brief Index of the pair with id `id`, -1 when there is none.
  int pair_index(const std::string& id) const;

  /// @brief A new map (obstacles only); every pair's planner is rebuilt when next needed.
  void set_map(std::shared_ptr<const MapContext> map);
  /// @brief Headquarters' zones; false (nothing changed) when they do not rasterise.
  bool set_zones(std::vector<Zone> zones, std::string* error);
  /// @brief True once a map was set.
  bool has_map() const { return static_cast<bool>(map_); }
  /// @brief The map as set (obstacles only).
  const std::shared_ptr<const MapContext>& map() const { return map_; }
  /// @brief Headquarters' zones in force.
  const std::vector<Zone>& zones() const { return zones_; }

  /// @brief The robots' tracked state.
  struct Track {
    std::optional<Pose2D> pose;  ///< [m, rad] last received
    RouteProgress progress;      ///< along the robot's current route
    bool on_rollback = false;    ///< hose robot: past its route's end, tracked on the rollback
  };
  /// @brief Records a robot's pose (shooter when `shooter`, else the hose robot) and updates
  /// its progress on the pair's active mission. Returns true when the robot has left its route
  /// (deviation above the limit) and did not before.
  bool set_pose(std::size_t pair, bool shooter, const Pose2D& pose);
  /// @brief The tracked state of a pair's shooter (`shooter`) or hose robot.
  const Track& track(std::size_t pair, bool shooter) const;

  /// @brief The active mission of a pair (std::nullopt: the pair is free).
  const std::optional<ActiveMission>& active(std::size_t pair) const;
  /// @brief Makes `m` the pair's active mission (planned or restored); other pairs' planners
  /// see its hose from now on.
  void set_active(std::size_t pair, ActiveMission m);
  /// @brief Frees a pair (its mission superseded); its hose is no obstacle any more. With
  /// `keep_obstacles` (its mission failed while under way) the laid hose and the shooter at its
  /// target stay obstacles for the other pairs until the pair gets its next mission.
  void clear_active(std::size_t pair, bool keep_obstacles = false);

  /// @brief Plans `request` for `pair` on the map with the zones and the other pairs'
  /// obstacles; when that fails and the obstacles are in the way, the reason names them.
  MissionPlan plan(std::size_t pair, const MissionRequest& request, const CancelFn& cancel = {});

  /// @brief The outcome of an assignment.
  struct Assignment {
    std::vector<int> pair_of;        ///< per request: pair index, -1 unassigned
    std::vector<MissionPlan> plans;  ///< per request: the plan (planned, or why not)
    std::vector<std::string> why;    ///< per unassigned request: why
  };
  /**
   * @brief Assigns `requests` (several fires at once) to the `free_pairs`: every request is
   * planned for every free pair (with the current obstacles), pairs are assigned by
   * assign_pairs, then the assigned plans are made in order of their time until water flows,
   * each with the hoses of those before it as obstacles (a request whose plan then fails takes
   * the next free pair). Planned requests become active missions (revision 1).
   */
  Assignment assign(const std::vector<MissionRequest>& requests,
                    const std::vector<std::size_t>& free_pairs, const CancelFn& cancel = {});

  /// @brief One mission's outcome of a re-check.
  struct Replan {
    std::size_t pair = 0;
    std::string mission_id;
    std::string reason;      ///< why it was invalidated (cause and what is blocked)
    bool replanned = false;  ///< a new revision is active
    bool unchanged = false;  ///< replanned to the same routes: nothing to publish
    MissionPlan plan;        ///< the replan (planned or the rejection)
  };
  /**
   * @brief Checks every active mission from its robots' progress (`cause`: "map update",
   * "hazard zones changed", ...) and replans the invalidated ones; missions still valid are not
   * touched. A failed replan keeps the old routes (the status says there is no replan).
   * Re-checks the others after a replan (its new hose may block them), at most pairs() rounds.
   */
  std::vector<Replan> recheck(const std::string& cause, const CancelFn& cancel = {});
  /// @brief Replans one pair's mission now (its robot left the route) with `reason`.
  Replan replan(std::size_t pair, const std::string& reason, const CancelFn& cancel = {});

  /// @brief The pair's blocked map (map, zones and the other pairs' obstacles).
  std::shared_ptr<const MapContext> blocked_map(std::size_t pair);

 private:
  struct PairState;
  FleetObstacles obstacles_for(std::size_t pair) const;
  MissionPlanner& planner(std::size_t pair);
  void invalidate_others(std::size_t pair);
  void update_progress(std::size_t pair);
  MissionRequest replan_request(std::size_t pair) const;

  std::vector<PairSpec> pairs_;
  MissionPlannerConfig base_;
  FleetParams params_;
  std::shared_ptr<const MapContext> map_;
  std::vector<Zone> zones_;
  std::vector<std::unique_ptr<PairState>> state_;
};

}  // namespace ffrs::coordinator
