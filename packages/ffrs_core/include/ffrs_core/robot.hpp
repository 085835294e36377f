/**
 * @file robot.hpp
 * @brief Robot model: rectangular footprint around the rear-axle centre and maximum curvature.
 */
#pragma once

#include <string>

namespace ffrs {

/// @brief Rectangular footprint; the pose is the rear-axle centre.
///
/// The rectangle spans `rear_overhang` behind and `length - rear_overhang` ahead of the
/// rear axle along the heading, and `width / 2` to each side.
struct Footprint {
  double length = 3.0;         ///< [m] overall length
  double width = 2.0;          ///< [m] overall width
  double rear_overhang = 0.5;  ///< [m] from the rear axle to the rear edge

  double front() const { return length - rear_overhang; }  ///< [m] rear axle to front edge
  /// Signed offset of the rectangle's centre ahead of the rear axle [m].
  double center_offset() const { return 0.5 * length - rear_overhang; }
};

/// @brief A steering-type, forward-only robot.
struct RobotModel {
  Footprint footprint{};
  double kappa_max = 0.2;  ///< [1/m] maximum curvature (inverse minimum turning radius)
};

/// @brief Checks the model; on failure writes the offending field to `error`.
bool validate(const RobotModel& robot, std::string* error);

}  // namespace ffrs
