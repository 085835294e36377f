/**
 * @file fire.hpp
 * @brief A fire named by headquarters instead of a shooting pose, the rules a shooting pose must
 *        meet, and the radiant heat model behind the heat zones.
 *
 * Radiant heat, point-source model (e.g. SFPE Handbook of Fire Protection Engineering, "point
 * source model"; Modak 1977): a fire of heat release rate Q [kW] radiates the fraction chi_r of it
 * evenly in all directions, so at distance d [m] from the fire's centre the incident flux is
 *     q(d) = chi_r Q / (4 pi d^2)   [kW/m^2].
 * When headquarters gives no Q, Q = q''_A * pi r^2 (the burning area times a heat release rate per
 * unit area, configuration). The zone where q exceeds a limit q_lim is the disc of radius
 *     d_lim = max(r, sqrt(chi_r Q / (4 pi q_lim))).
 *
 * A candidate shooting pose (rear-axle pose of the water-shooting robot; the cannon sits
 * `cannon_offset` ahead of the rear axle) qualifies when
 *   - range: the cannon's distance to the fire's edge, |cannon - c| - r, is in
 *     [range_min, range_max];
 *   - aim: the bearing from the cannon to the fire's centre is within +-yaw_range of the heading;
 *   - heat: q at the point of the robot's footprint nearest the fire is at most robot_heat_limit
 *     (equivalently the footprint stays out of the robots' heat zone), and the hose's coupling
 *     (centre of the shooter's rear edge) lies outside the hose's heat zone;
 *   - line of sight: every cell that the segment from the cannon towards the fire's centre, up
 *     to `los_margin` before the fire's edge, passes through is free in the map as given
 *     (without zones: the jet flies over a hazard zone, not through a wall);
 *   - wind: when the wind speed is at least wind_min_speed, the cannon is not downwind, that is
 *     the angle between the wind's direction (where the air moves to) and the direction from the
 *     fire's centre to the cannon exceeds downwind_half_angle;
 *   - reach: the whole mission plans at that pose (MissionPlanner: shooter route, hose robot's
 *     route, schedule, rollback, laid hose within its length and bend radius), on the map with
 *     the heat zones blocked (robots' routes out of the robot zone, the rollback and so the laid
 *     hose out of the hose zone, see MissionRequest::hose_zones).
 * Among the qualifying poses the one with the smallest objective
 *     J = time until water flows [s] + heat_weight * q_robot / robot_heat_limit
 *         + wind_weight * (1 + cos a) / 2   (with wind; a: the wind's direction vs fire -> cannon)
 * is chosen, where the time until water flows is the mission's approach time (schedule end,
 * both robots at the target) plus the rollback time.
 */
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ffrs_core/types.hpp"

namespace ffrs::coordinator {

/// @brief A fire as headquarters names it (ffrs_msgs/Fire).
struct Fire {
  Point2 center{};                 ///< [m] centre of the burning area
  double radius = 0.0;             ///< [m] radius of the burning area, >= 0
  double heat_release_rate = 0.0;  ///< [kW] Q; 0: unknown, hrr_per_area * pi r^2 is used
  double wind_direction = 0.0;     ///< [rad] direction the air moves to (map frame)
  double wind_speed = 0.0;         ///< [m/s] 0: no wind
};

/// @brief Checks a fire: finite values, radius >= 0, Q >= 0, wind speed >= 0. `why` says which.
bool validate(const Fire& fire, std::string* why);

/// @brief The cannon, heat, wind and candidate settings of fire missions.
struct FireParams {
  // Cannon (defaults for a 4000 L/min water-cannon robot at 1 MPa).
  double range_min = 10.0;  ///< [m] closest distance from the cannon to the fire's edge
  double range_max = 60.0;  ///< [m] effective range to the fire's edge
  double yaw_range = 60.0 * kPi / 180.0;  ///< [rad] cannon yaw either side of the heading
  double cannon_offset = 1.0;             ///< [m] cannon ahead of the rear axle along the heading
  // Radiant heat (point-source model above).
  double radiant_fraction = 0.3;   ///< chi_r, fraction of Q radiated
  double hrr_per_area = 1000.0;    ///< [kW/m^2] q''_A when the fire has no Q
  double robot_heat_limit = 12.5;  ///< [kW/m^2] most flux the robots may stand in
  double hose_heat_limit = 8.0;    ///< [kW/m^2] most flux the laid hose may lie in
  // Wind.
  double wind_min_speed = 1.0;  ///< [m/s] below this the wind rule does not apply
  double downwind_half_angle = 45.0 * kPi / 180.0;  ///< [rad] half-angle of the downwind sector
  // Line of sight.
  double los_margin = 1.0;  ///< [m] the last part before the fire's edge is not checked
  // Candidates: positions on rings around the fire, headings about the bearing to the fire.
  double ring_step = 5.0;                    ///< [m] between rings (from range_min to range_max)
  double bearing_step = 10.0 * kPi / 180.0;  ///< [rad] between positions on a ring
  std::vector<double> heading_offsets = {0.0, -30.0 * kPi / 180.0, 30.0 * kPi / 180.0};  ///< [rad]
  // Choice.
  double heat_weight = 10.0;  ///< [s] weight of q_robot / robot_heat_limit in the objective
  /// [s] weight of the closeness to the downwind side, (1 + cos a) / 2, with wind
  double wind_weight = 10.0;
  /// Candidates are planned in the order of their estimate (the bound below) until
  /// `max_full_plans` were tried or the next one's bound times `bound_scale` is no better than
  /// the best plan: planned objectives were at least 1.13 to 1.22 times their bound in
  /// brute-force runs on the default map (ffrs_fire_bench --exhaustive --list).
  int max_full_plans = 6;              ///< most candidates planned per fire mission
  double bound_scale = 1.2;            ///< the bound's factor in that stop rule (>= 1)
  double candidate_time_budget = 0.5;  ///< [s] per full plan of one candidate
  /// [s] candidates after the first are planned only until this much time has passed since the
  /// mission started (the first always has its candidate_time_budget): the fire mission's budget.
  double time_budget = 0.9;
  /// [s] once a pose is planned, other candidates are planned only until this much time has
  /// passed since the mission started.
  double improve_time_budget = 0.15;
  /// Plan every statically qualifying candidate in full (brute force; for tests and
  /// benchmarks), instead of best-first by the estimate of the objective.
  bool exhaustive = false;
};

/// @brief Checks the parameters; names the first bad field in `error`.
bool validate(const FireParams& params, std::string* error);

/// @brief [kW] Q of a fire: its heat_release_rate, or hrr_per_area * pi r^2 when that is 0.
double heat_release_rate(const Fire& fire, const FireParams& params);

/// @brief [kW/m^2] point-source flux chi_r Q / (4 pi d^2) at distance d [m] from the centre
/// (d is clamped to at least 0.1 m).
double radiant_flux(const Fire& fire, const FireParams& params, double d);

/// @brief [m] radius of the disc around the fire's centre where the flux exceeds `limit`
/// [kW/m^2]: max(r, sqrt(chi_r Q / (4 pi limit))).
double heat_zone_radius(const Fire& fire, const FireParams& params, double limit);

/// @brief Why a candidate shooting pose was not chosen (counted per reason).
enum class CandidateVerdict : std::uint8_t {
  kChosen = 0,
  kQualified,      ///< met every rule, planned in full, not the best
  kNotTried,       ///< met the static rules, not planned in full (bound or plan limit)
  kOutsideMap,     ///< footprint or cannon outside the map
  kBlocked,        ///< footprint in an obstacle or a hazard zone (other than the heat zone)
  kOutOfRange,     ///< distance to the fire's edge outside [range_min, range_max]
  kAim,            ///< bearing to the fire outside the cannon's yaw range
  kHeat,           ///< flux at the footprint above robot_heat_limit, or coupling in hose zone
  kLineOfSight,    ///< the jet crosses an occupied cell
  kDownwind,       ///< in the downwind sector
  kUnreachable,    ///< a robot cannot get there or the hose cannot reach the water source
  kMissionFailed,  ///< planned in full, the mission was rejected (see the candidate's reason)
  kWorse,          ///< its shooter route alone already takes longer than the best plan's J
};
/// @brief Snake-case name ("out_of_range", "line_of_sight", ...).
const char* to_string(CandidateVerdict v);

/// @brief One candidate shooting pose and what became of it.
struct FireCandidate {
  Pose2D pose{};  ///< [m, rad] shooter's rear-axle pose
  CandidateVerdict verdict = CandidateVerdict::kNotTried;
  double edge_distance = 0.0;  ///< [m] cannon to the fire's edge
  double flux = 0.0;           ///< [kW/m^2] at the nearest footprint point
  /// [s] estimate of the objective (static qualifiers): the routes' octile and Dubins floors,
  /// the heat and wind terms and the hose's turn-around (docs/fire_missions.md)
  double bound = 0.0;
  double objective = 0.0;      ///< [s] J, when planned in full and planned
  double plan_ms = 0.0;        ///< [ms] time of its full plan (0 when not planned in full)
  double approach_time = 0.0;  ///< [s] planned approach (both robots at the pose), when planned
  double rollback_time = 0.0;  ///< [s] planned rollback, when planned
  std::string reason;          ///< the mission's rejection, when planned in full and rejected
};

/// @brief What a fire mission chose and why (part of MissionPlan when the request has a fire).
struct FireReport {
  Fire fire{};
  double heat_release_rate = 0.0;  ///< [kW] Q used
  double robot_zone_radius = 0.0;  ///< [m] flux > robot_heat_limit inside
  double hose_zone_radius = 0.0;   ///< [m] flux > hose_heat_limit inside
  bool wind_applies = false;       ///< wind_speed >= wind_min_speed
  std::vector<FireCandidate> candidates;
  int chosen = -1;         ///< index into candidates, -1 when none qualified
  Point2 cannon{};         ///< [m] chosen cannon position
  Point2 aim_point{};      ///< [m] where the line of sight meets the fire's edge
  double objective = 0.0;  ///< [s] J of the chosen pose
  double flux = 0.0;       ///< [kW/m^2] at the chosen pose
  int full_plans = 0;      ///< candidates planned in full
  /// Candidates per verdict, indexed by CandidateVerdict.
  std::vector<int> counts;
  std::string summary;  ///< "chosen ... because ..." or the counts of a rejection
};

}  // namespace ffrs::coordinator
