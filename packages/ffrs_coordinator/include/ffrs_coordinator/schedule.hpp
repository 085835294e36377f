/**
 * @file schedule.hpp
 * @brief Time-stepped following schedule of the water-shooting robot (leader) and the
 *        hose-extension robot (follower) on their routes.
 *
 * The follower's route first runs from its own pose to the leader's route (the join part, arc
 * length `join_hose_s` on the follower's route) and from there along the leader's route, starting
 * at arc length `join_route_s` of the leader's route. Once the follower has joined, its position
 * on the leader's route is r = join_route_s + (s_hose - join_hose_s) and the gap along the route
 * is s_shooter - r.
 *
 * Model, steps of dt: the leader advances at its speed but never beyond
 * r_eff + gap_max (r_eff = r once joined, join_route_s before), so it waits when the gap would
 * exceed gap_max; then the follower advances at its speed but never so far that its position on
 * the route comes within gap_min of the leader, so it waits when the gap would drop below
 * gap_min. The follower starts after a delay chosen so that it reaches the junction when the
 * leader is `join_gap_target` past it. Both footprints are checked against each other at every
 * sample; when they come closer than `robot_clearance` before the follower has joined, the start
 * delay grows by `delay_step` and the schedule is recomputed.
 */
#pragma once

#include <string>
#include <vector>

#include "ffrs_core/robot.hpp"
#include "ffrs_core/types.hpp"

namespace ffrs::coordinator {

/// @brief Parameters of the schedule.
struct ScheduleParams {
  double dt = 0.1;                 ///< [s] time step and sample spacing (> 0)
  double gap_min = 8.0;            ///< [m] smallest gap along the route once joined
  double gap_max = 25.0;           ///< [m] largest gap along the route once joined
  double shooter_speed = 1.0;      ///< [m/s] leader speed (> 0)
  double hose_speed = 1.0;         ///< [m/s] follower speed (> 0)
  double join_gap_target = 10.0;   ///< [m] gap aimed at when the follower reaches the junction
  double robot_clearance = 0.3;    ///< [m] smallest footprint separation at every sample
  double delay_step = 1.0;         ///< [s] start-delay increment when the footprints meet
  int max_delay_increments = 120;  ///< give up after this many increments
};

/// @brief Positions at one instant (fields of ffrs_msgs/ScheduleSample plus `joined`).
struct ScheduleSample {
  double t = 0.0;          ///< [s] from mission start
  double s_shooter = 0.0;  ///< [m] arc length along the shooter's route
  double s_hose = 0.0;     ///< [m] arc length along the hose robot's route
  /// [m] s_shooter - (join_route_s + s_hose - join_hose_s): the gap along the route once
  /// joined; before joining it also counts the follower's remaining distance to the junction.
  double gap = 0.0;
  bool joined = false;  ///< the follower is on the leader's route
};

/// @brief A complete schedule, from both robots at their starts to both at their stops.
struct Schedule {
  bool ok = false;
  std::string reason;                   ///< why not ok
  double dt = 0.1;                      ///< [s]
  double hose_start_delay = 0.0;        ///< [s] the follower stands still until then
  std::vector<ScheduleSample> samples;  ///< every dt, first at t = 0, last with both arrived
  double min_gap = 0.0;                 ///< [m] smallest gap over the joined samples
  double max_gap = 0.0;                 ///< [m] largest gap over the joined samples
  double join_time = 0.0;               ///< [s] first joined sample
  double min_separation = 0.0;          ///< [m] smallest footprint separation over all samples
  double shooter_arrival = 0.0;         ///< [s] the leader reaches the end of its route
  double hose_arrival = 0.0;            ///< [s] the follower reaches the end of its route
  double shooter_wait = 0.0;            ///< [s] time the leader stood still before arriving
  double hose_wait = 0.0;               ///< [s] time the follower stood still after its delay
};

/**
 * @brief Computes the schedule.
 * @param shooter_route  leader's route, rear-axle poses [m, rad]
 * @param hose_route     follower's route: join part, then a copy of the leader's route
 * @param join_route_s   [m] arc length on the leader's route where the follower joins
 * @param join_hose_s    [m] arc length on the follower's route of the same point (> 0)
 * @param shooter, hose  footprints, for the mutual clearance check
 * @return the schedule; `ok` false with a reason for bad input, a gap limit broken, a deadlock
 *         or footprints that meet
 */
Schedule build_schedule(const Path& shooter_route, const Path& hose_route, double join_route_s,
                        double join_hose_s, const Footprint& shooter, const Footprint& hose,
                        const ScheduleParams& params);

/**
 * @brief Checks the gap invariant of a schedule: every joined sample within [gap_min, gap_max]
 *        (1e-9 m tolerance), times increasing, positions never decreasing.
 * @return true, or false with the first violation in `error`
 */
bool verify_schedule(const Schedule& schedule, double gap_min, double gap_max, std::string* error);

}  // namespace ffrs::coordinator
