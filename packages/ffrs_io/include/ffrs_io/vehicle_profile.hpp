/**
 * @file vehicle_profile.hpp
 * @brief Vehicle profiles: a robot's footprint and turning radius with the planner and smoother
 *        settings that suit it, read from YAML (config/profiles/NAME.yaml). The `robot:` and
 *        `planner:` sections use the same keys as those sections of config/planner.yaml.
 *
 * Example (config/profiles/haul_truck.yaml):
 * @code
 * name: haul_truck
 * description: 40 t class haul truck, 11 m x 3.4 m, 9 m turning radius
 * robot: {length: 11.0, width: 3.4, rear_overhang: 2.5, kappa_max: 0.111}
 * planner: {collision_margin: 0.3, search: {step: 2.4}}
 * @endcode
 */
#pragma once

#include <map>
#include <string>

#include "ffrs_core/planner.hpp"
#include "ffrs_io/yaml_fields.hpp"

namespace ffrs::io {

/**
 * @brief The YAML fields of the `robot:` and `planner:` sections bound to one PlannerParams.
 *
 * robot: length, width, rear_overhang [m], kappa_max [1/m]. planner: the keys of
 * ffrs::PlannerParams with `search:` (SearchParams) and `smoother:` (SmootherParams, `mode`
 * original|proposed) sub-sections. Not copyable: the section setters point into this object.
 */
class PlannerParamFields {
 public:
  explicit PlannerParamFields(PlannerParams* params);
  PlannerParamFields(const PlannerParamFields&) = delete;
  PlannerParamFields& operator=(const PlannerParamFields&) = delete;

  std::map<std::string, yaml::Setter> robot;    ///< the `robot:` section's keys
  std::map<std::string, yaml::Setter> planner;  ///< the `planner:` section's keys

  /// @brief After reading: checks the smoother mode and ffrs::validate(); the error names the
  /// YAML key ("key 'planner.search.step' must be > 0").
  bool finish(std::string* error);

 private:
  PlannerParams* params_;
  std::string mode_;
  std::map<std::string, yaml::Setter> search_, smoother_;
};

/// @brief A named vehicle profile.
struct VehicleProfile {
  std::string name;         ///< short name ("water_shooter")
  std::string description;  ///< one line for people
  PlannerParams params;     ///< robot model and planner settings
};

/// @brief Parses a profile from YAML text, starting from the values already in `profile`
/// (keys a profile leaves out keep them). Unknown keys and bad values are rejected.
bool parse_vehicle_profile(const std::string& yaml_text, VehicleProfile* profile,
                           std::string* error);

/// @brief Reads a profile file; errors are prefixed with the path.
bool load_vehicle_profile(const std::string& path, VehicleProfile* profile, std::string* error);

}  // namespace ffrs::io
