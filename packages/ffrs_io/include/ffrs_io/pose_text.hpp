/**
 * @file pose_text.hpp
 * @brief Poses written on a command line: "x,y,yaw_deg" (metres, degrees).
 */
#pragma once

#include <optional>
#include <string>

#include "ffrs_core/types.hpp"

namespace ffrs::io {

/// @brief Parses "x,y,yaw_deg" ([m], [m], [deg]) into a pose with yaw in [rad]. Every field
/// must be a finite number with nothing after it; with `yaw_optional`, "x,y" gives yaw 0.
/// On failure returns std::nullopt and a message naming the text.
std::optional<Pose2D> parse_pose_deg(const std::string& text, std::string* error,
                                     bool yaw_optional = false);

}  // namespace ffrs::io
