/**
 * @file mission_intake.hpp
 * @brief The one validation of a received ffrs_msgs/Mission: its id, its content (frames,
 *        finite poses and numbers) and the request limits, with every "0 means default"
 *        resolved, giving the MissionRequest that the coordinator plans or the reason it is
 *        rejected.
 */
#pragma once

#include <optional>
#include <string>

#include "ffrs_coordinator/mission.hpp"
#include "ffrs_msgs/msg/Mission.h"

namespace ffrs::fleet {

/// @brief A received mission after validation.
struct MissionIntake {
  std::string id;         ///< mission id as received ("mission" when empty)
  std::string status_id;  ///< id to answer under (shortened when the id itself is invalid)
  /// The request (robot poses not yet filled in), or std::nullopt when the mission is invalid.
  std::optional<coordinator::MissionRequest> request;
  std::string reason;   ///< why the mission is invalid ("" when valid)
  std::string pair_id;  ///< the pair the mission names ("": the coordinator assigns one)
};

/**
 * @brief Validates a Mission message: the id (at most kMaxMissionIdLength bytes, one line),
 * the content (dds::mission_from_msg: frames `frame_id`, finite poses, numbers finite and >= 0;
 * with has_fire the fire instead of the target pose, mapped into MissionRequest::fire) and the
 * request limits (coordinator::validate); a 0 in hose_length, gap_min, gap_max, shooter_speed
 * or hose_speed takes MissionRequest's default. `pair_id` is at most 64 bytes on one line.
 * Strings of `msg` are read during the call only.
 */
MissionIntake mission_request_from_msg(const ffrs_msgs_msg_dds__Mission_& msg,
                                       const std::string& frame_id);

}  // namespace ffrs::fleet
