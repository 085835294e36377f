/**
 * @file state_store.hpp
 * @brief What the coordinator publishes for a mission (PublishedPlan) and the state file that
 *        keeps it across restarts.
 *
 * File format (text, one item per line; doubles in hexadecimal "%a", so they read back bit for
 * bit):
 * @code
 * ffrs_coordinator_state 2
 * mission ID
 * current 0|1
 * stamp SEC NANOSEC
 * figures PLAN_MS SHOOTER_LENGTH HOSE_ROUTE_LENGTH ROLLBACK_LENGTH HOSE_USED
 * path shooter N      (then N lines "x y yaw"; likewise hose, rollback, laid_hose)
 * schedule HOSE_START_DELAY N   (then N lines "t s_shooter s_hose gap")
 * time_to_water T
 * fire 0              (or: fire 1 X Y RADIUS HRR WIND_DIRECTION WIND_SPEED ROBOT_ZONE HOSE_ZONE)
 * shooting_pose 0     (or: shooting_pose 1 X Y YAW)
 * summary N           (then a line of N bytes: the reason of a planned fire mission)
 * candidates N        (then N lines "x y yaw verdict")
 * end
 * @endcode
 * Version 1 files (without the lines from time_to_water on) are read as plans without a fire.
 *
 * The coordinator's state file of several pairs (save_state / load_state) is version 3:
 * @code
 * ffrs_coordinator_state 3
 * plans N
 * (N times:) pair PAIR_ID
 *            revision R
 *            revision_reason N   (then a line of N bytes)
 *            request 0|1 SHOOTER_X Y YAW HOSE_X Y YAW TARGET_X Y YAW SOURCE_X Y HAS_YAW YAW
 *                    HOSE_LENGTH GAP_MIN GAP_MAX SHOOTER_SPEED HOSE_SPEED
 *            (then the lines of a version 2 plan from "mission" to "end")
 * end
 * @endcode
 * load_state reads version 1 and 2 files too, as one plan of the first pair.
 */
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "ffrs_coordinator/mission.hpp"
#include "ffrs_core/types.hpp"

namespace ffrs::fleet {

/// @brief [bytes] longest mission id accepted (ids are echoed in statuses and stored here).
inline constexpr std::size_t kMaxMissionIdLength = 256;

/// @brief One candidate shooting pose of a fire mission as the status carries it.
struct PublishedCandidate {
  Pose2D pose{};             ///< [m, rad] shooter's rear-axle pose
  std::uint8_t verdict = 0;  ///< coordinator::CandidateVerdict
};

/// @brief What the coordinator last published for a mission: exactly the samples written, so
/// that a restarted coordinator can publish them again unchanged.
struct PublishedPlan {
  std::string mission_id;
  bool current = true;                      ///< false once superseded by a newer mission
  std::int32_t sec = 0;                     ///< header stamp of every published sample [s]
  std::uint32_t nanosec = 0;                ///< [ns]
  Path shooter, hose, rollback, laid_hose;  ///< poses [m, rad]
  double hose_start_delay = 0.0;            ///< [s]
  std::vector<coordinator::ScheduleSample> schedule;
  double plan_ms = 0, shooter_length = 0, hose_route_length = 0, rollback_length = 0,
         hose_used = 0;      ///< figures of the MissionStatus [ms, m]
  double time_to_water = 0;  ///< [s] approach + rollback (MissionPlan::mission_time)
  // Fire missions (MissionStatus: has_fire, fire, zone radii, shooting pose, candidates).
  bool has_fire = false;
  coordinator::Fire fire{};
  double robot_zone_radius = 0, hose_zone_radius = 0;  ///< [m]
  bool has_shooting_pose = false;
  Pose2D shooting_pose{};  ///< [m, rad] the chosen pose (= the shooter route's end)
  std::string summary;     ///< FireReport::summary: why this pose (one line)
  std::vector<PublishedCandidate> candidates;
  // Fleet (state file version 3).
  std::string pair_id;                  ///< the pair the plan is for ("": a version 1/2 file)
  std::uint32_t revision = 1;           ///< plan revision (1: the first plan)
  std::string revision_reason;          ///< why this revision was planned (one line)
  bool has_request = false;             ///< `request` holds what the plan was made from
  coordinator::MissionRequest request;  ///< for replanning after a restart (fire from `fire`)
};

/// @brief The plan set of a planned mission, stamped `sec`/`nanosec`; for a rejected one only
/// the figures and the fire fields (the status carries them) are meaningful. The shooting pose
/// is set for a planned fire mission only.
PublishedPlan published_plan_of(const coordinator::MissionPlan& plan, std::int32_t sec = 0,
                                std::uint32_t nanosec = 0);

/// @brief Writes `plan` to `path` atomically (temporary file, fsync, rename); false with a
/// reason on failure.
bool save_published_plan(const std::string& path, const PublishedPlan& plan, std::string* error);

/// @brief Reads a file written by save_published_plan; std::nullopt with a reason naming the
/// file and the first bad item when it is missing, malformed or truncated.
std::optional<PublishedPlan> load_published_plan(const std::string& path, std::string* error);

/// @brief Writes the plans of every pair (version 3) to `path` atomically.
bool save_state(const std::string& path, const std::vector<PublishedPlan>& plans,
                std::string* error);

/// @brief Reads a file of save_state, or of save_published_plan (one plan, pair_id "").
std::optional<std::vector<PublishedPlan>> load_state(const std::string& path, std::string* error);

/// @brief The coordinator's memory of one mission id: its last state and whether it was ever
/// planned (a planned id is never planned again).
struct MissionRecord {
  std::string id;
  coordinator::MissionState state = coordinator::MissionState::kAccepted;
  bool planned = false;
  std::string reason;  ///< of the last state (one line)
};

/// @brief Writes the mission ledger (oldest first) to `path` atomically, as the plan file.
/// Format: "ffrs_coordinator_missions 1", then per mission a line "STATE PLANNED ID_BYTES
/// REASON_BYTES" followed by the id and the reason and a newline.
bool save_mission_ledger(const std::string& path, const std::vector<MissionRecord>& records,
                         std::string* error);

/// @brief Reads a file written by save_mission_ledger; std::nullopt with a reason on a missing,
/// malformed or truncated file.
std::optional<std::vector<MissionRecord>> load_mission_ledger(const std::string& path,
                                                              std::string* error);

}  // namespace ffrs::fleet
