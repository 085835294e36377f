/**
 * @file mission.hpp
 * @brief Mission request, configuration and plan of the fleet coordinator. The fields
 *        map one to one onto ffrs_msgs/Mission, MissionStatus and Schedule (idl/ffrs_msgs/msg).
 */
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "ffrs_coordinator/fire.hpp"
#include "ffrs_coordinator/hose.hpp"
#include "ffrs_coordinator/schedule.hpp"
#include "ffrs_core/planner.hpp"
#include "ffrs_core/robot.hpp"
#include "ffrs_core/types.hpp"
#include "ffrs_core/zones.hpp"

namespace ffrs::coordinator {

/// [m] hose length when a mission gives none (ffrs_msgs/Mission: hose_length 0 -> 300).
inline constexpr double kDefaultHoseLength = 300.0;

/**
 * @brief [m] hose kept in reserve at EACH end of the laid hose: at the coupling, for the hose's
 * own bend out of the coupling and the part dragged while the hose robot turns around (the laid
 * line is a taut-hose idealisation); at the water source, for the firefighters to carry the end
 * from the hose robot (which stops within the source tolerance) to the hydrant outlet and couple
 * it. 5 m is one turning radius, enough for a hand-laid bend at the hydrant.
 */
inline constexpr double kHoseEndSlack = 5.0;

/// @brief Headquarters' order plus the robots' current poses (ffrs_msgs/Mission + pose topics).
struct MissionRequest {
  std::string mission_id;
  Pose2D shooter_pose{};  ///< water-shooting robot's rear-axle pose now [m, rad]
  Pose2D hose_pose{};     ///< hose-extension robot's rear-axle pose now [m, rad]
  Pose2D target{};        ///< where the shooter must stand, exact cannon heading [m, rad]
  /// A fire instead of a target: the shooting pose is chosen (fire.hpp), `target` is ignored.
  std::optional<Fire> fire;
  Point2 water_source{};  ///< hydrant position [m]
  bool water_source_has_heading = false;
  double water_source_yaw = 0.0;            ///< [rad] hose robot's heading at the source, if given
  double hose_length = kDefaultHoseLength;  ///< [m], 0 means kDefaultHoseLength
  double gap_min = 8.0;                     ///< [m] following gap along the route, lower limit
  double gap_max = 25.0;                    ///< [m] following gap along the route, upper limit
  double shooter_speed = 1.0;               ///< [m/s]
  double hose_speed = 1.0;                  ///< [m/s]
  /// [s] a plan whose shooter route alone takes longer (length / shooter_speed) is abandoned
  /// after that route (Rejection::kNotBetter): a fire mission's bound on its best plan so far.
  double approach_limit = std::numeric_limits<double>::infinity();
  /// Keep-outs of the rollback, so of the laid hose, beyond the planner's map and zones (a
  /// fire mission puts the fire's hose heat zone here).
  std::vector<Zone> hose_zones;
};

/// @brief [m] the hose length of a request: its hose_length, kDefaultHoseLength for 0.
inline double hose_length_of(const MissionRequest& request) {
  return request.hose_length == 0.0 ? kDefaultHoseLength : request.hose_length;
}

/**
 * @brief Checks a request without the map: finite poses and water source, a finite hose length
 * > 0 m (0: the default), 0 < gap_min < gap_max, finite speeds > 0 m/s. On failure `reason`
 * (when given) says why, starting "invalid request: ".
 */
bool validate(const MissionRequest& request, std::string* reason);

/// @brief Configuration of a MissionPlanner (fixed for its lifetime).
struct MissionPlannerConfig {
  RobotModel shooter_robot{};  ///< water-shooting robot (default 3.0 x 2.0 m, kappa 0.2 1/m)
  RobotModel hose_robot{};     ///< hose-extension robot (default 3.0 x 2.0 m, kappa 0.2 1/m)
  PlannerParams planner{};     ///< core planner parameters; `robot` is replaced per robot
  HoseParams hose{};           ///< bend limit of the laid hose
  double hose_end_slack = kHoseEndSlack;  ///< [m] reserve at each end of the hose
  double source_tolerance = 2.0;          ///< [m] the hose must end this close to the water source
  int source_headings = 16;  ///< candidate headings at a water source without a heading
  /// Plan every candidate heading (keep the shortest hose) instead of the guided search: the
  /// bearing, the approach direction of that path, then neighbouring headings while the hose
  /// gets shorter (at most `max_source_plans` of them).
  bool source_heading_exhaustive = false;
  int max_source_plans = 4;
  /// Candidates tried at each further stop gap after the turn-around failed at the first one.
  int retry_source_plans = 3;
  /// Guided search: give up a stop after this many rollback paths whose laid hose does not fit
  /// (the turn-around at the target decides that, hardly the heading at the source).
  int max_hose_failures = 3;
  /// [m] stop gap = gap_min + gap_margin (at most gap_max; the middle of the band when the
  /// margin does not fit), increased until the footprints are apart.
  double gap_margin = 2.0;
  double gap_step = 0.5;            ///< [m] increment of the stop gap
  double robot_clearance = 0.5;     ///< [m] footprint separation of the two robots at the target
  double schedule_clearance = 0.3;  ///< [m] footprint separation at every schedule sample
  double shooter_block_inflation = 0.3;  ///< [m] shooter rectangle blocked for the rollback
  /// [m] arc lengths along the shooter's route tried as the hose robot's junction, in order.
  std::vector<double> join_offsets = {0.0, 5.0, 10.0, 15.0, 20.0, 30.0, 45.0};
  double schedule_dt = 0.1;           ///< [s]
  double route_time_budget = 0.0;     ///< [s] shooter route plan, 0 = the planner's search budget
  double join_time_budget = 0.25;     ///< [s] per plan of the hose robot to a junction
  double rollback_time_budget = 0.3;  ///< [s] per rollback plan (one per source heading)
  /// [s] once a rollback fits, each further candidate has 4 times the best plan's time, but at
  /// least this (and at most rollback_time_budget).
  double rollback_improve_min_budget = 0.05;
  double mission_time_budget = 5.0;  ///< [s] the whole mission; exceeded -> rejected
  /// [m] distances from the coupling of the via poses tried when the hose cannot follow the
  /// direct rollback (see MissionPlanner), in order.
  std::vector<double> via_distances = {10.0, 15.0, 20.0};
  double via_time_budget = 0.1;  ///< [s] per turn-around plan to a via pose
  int via_candidates = 3;        ///< via poses (directions) tried, in order
  FireParams fire{};             ///< cannon, heat and candidates of fire missions
};

/// @brief Checks the configuration; names the first bad field in `error`.
bool validate(const MissionPlannerConfig& config, std::string* error);

/// @brief Mission states, numbered as in ffrs_msgs/MissionStatus.
enum class MissionState : std::uint8_t {
  kAccepted = 0,
  kPlanning = 1,
  kPlanned = 2,
  kRejected = 3,
  kSuperseded = 4,
};
/// @brief "accepted", "planning", "planned", "rejected", "superseded".
const char* to_string(MissionState s);

/// @brief Why a mission was rejected (machine-readable companion of the reason text).
enum class Rejection {
  kNone,
  kInvalidRequest,          ///< non-finite pose, bad speeds, gaps or hose length
  kShooterRouteInfeasible,  ///< the core found no route to the target
  kNoRoomAtTarget,          ///< the hose robot cannot stop behind the shooter within the gaps
  kHoseRouteInfeasible,     ///< no junction gives a valid hose robot route and schedule
  kNoTurnAround,            ///< the source is reachable, but not by turning at the target
  kWaterSourceUnreachable,  ///< the source is blocked, outside the map or not reachable
  kHoseTooShort,            ///< laid hose + slack exceeds the hose length
  kTimeBudget,              ///< mission_time_budget exhausted
  kCancelled,               ///< the caller's cancel function asked to stop
  kNoShootingPose,          ///< fire mission: no candidate pose meets every rule
  kHoseInHeatZone,          ///< the laid hose enters a hose keep-out (heat zone)
  kNotBetter,               ///< the shooter's route exceeded the request's approach_limit
  kBlockedByHose,           ///< fleet: only routes across another pair's hose or shooter exist
  kNoReplan,                ///< fleet: an invalidated mission cannot be planned again now
};
/// @brief Snake-case name of a rejection ("hose_too_short", ...).
const char* to_string(Rejection r);

/// @brief Wall-clock times of the stages of one mission plan [ms].
struct MissionTimings {
  double shooter_ms = 0.0;   ///< shooter route
  double hose_ms = 0.0;      ///< hose robot's join plan(s), merging, validation, schedule
  double map_ms = 0.0;       ///< blocked map, distance field and rollback planner
  double rollback_ms = 0.0;  ///< rollback plans and laid hose
  double total_ms = 0.0;     ///< the whole plan() call
  int core_plans = 0;        ///< Planner::plan calls
};

/// @brief Outcome of a mission: routes, hose, schedule and figures, or a rejection reason.
struct MissionPlan {
  std::string mission_id;
  MissionState state = MissionState::kRejected;  ///< kPlanned or kRejected
  Rejection rejection = Rejection::kInvalidRequest;
  std::string reason;  ///< specific text for a rejection (e.g. "hose too short by 42.3 m: ...")

  Path shooter_route;   ///< shooter's pose -> target (exact heading), validated by the core
  Path hose_route;      ///< hose robot's pose -> junction -> shooter's route -> stop pose
  Path rollback_route;  ///< stop pose -> turn-around -> water source, shooter blocked
  LaidHose laid_hose;   ///< coupling -> touchdown -> along the rollback to the source
  Schedule schedule;    ///< following schedule of the approach

  Pose2D hose_stop{};            ///< hose robot's stop pose behind the shooter [m, rad]
  Pose2D rollback_goal{};        ///< where the rollback ends, near the water source [m, rad]
  double stop_gap = 0.0;         ///< [m] gap along the route at the target
  double stop_separation = 0.0;  ///< [m] footprint separation of the robots at the target
  double join_route_s = 0.0;     ///< [m] arc length of the junction on the shooter's route
  double join_hose_s = 0.0;      ///< [m] arc length of the junction on the hose robot's route

  double shooter_length = 0.0;     ///< [m] shooter's route
  double hose_route_length = 0.0;  ///< [m] hose robot's route to its stop
  double rollback_length = 0.0;    ///< [m]
  double hose_laid = 0.0;          ///< [m] laid hose polyline
  double hose_used = 0.0;          ///< [m] laid hose + 2 x slack
  double hose_spare = 0.0;         ///< [m] hose length - hose_used (negative: too short)
  double hose_end_distance = 0.0;  ///< [m] hose end to the water source
  double approach_time = 0.0;      ///< [s] both robots at the target (schedule end)
  double rollback_time = 0.0;      ///< [s] rollback at the hose robot's speed
  double mission_time = 0.0;       ///< [s] approach + rollback

  /// Fire missions: the candidates, the chosen pose (= shooter_route's end) and why.
  std::optional<FireReport> fire;

  MissionTimings timing;
  std::vector<std::string> notes;  ///< what was tried (junctions, gaps, headings)
};

}  // namespace ffrs::coordinator
