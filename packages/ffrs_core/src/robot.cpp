#include "ffrs_core/robot.hpp"

#include <cmath>

namespace ffrs {

bool validate(const RobotModel& robot, std::string* error) {
  auto fail = [&](const char* what) {
    if (error) *error = what;
    return false;
  };
  const Footprint& f = robot.footprint;
  if (!std::isfinite(f.length) || f.length <= 0.0 || f.length > 100.0)
    return fail("robot.length must be in (0, 100] m");
  if (!std::isfinite(f.width) || f.width <= 0.0 || f.width > 50.0)
    return fail("robot.width must be in (0, 50] m");
  if (!std::isfinite(f.rear_overhang) || f.rear_overhang < 0.0 || f.rear_overhang >= f.length)
    return fail("robot.rear_overhang must be in [0, length) m");
  if (!std::isfinite(robot.kappa_max) || robot.kappa_max <= 0.0 || robot.kappa_max > 10.0)
    return fail("robot.kappa_max must be in (0, 10] 1/m");
  return true;
}

}  // namespace ffrs
