#include "ffrs_io/vehicle_profile.hpp"

namespace ffrs::io {
using namespace yaml;

PlannerParamFields::PlannerParamFields(PlannerParams* params)
    : params_(params), mode_(to_string(params->smoother.mode)) {
  PlannerParams& p = *params;
  robot = {{"length", number(&p.robot.footprint.length)},
           {"width", number(&p.robot.footprint.width)},
           {"rear_overhang", number(&p.robot.footprint.rear_overhang)},
           {"kappa_max", number(&p.robot.kappa_max)}};
  SearchParams& s = p.search;
  search_ = {{"xy_resolution", number(&s.xy_resolution)},
             {"heading_bins", number(&s.heading_bins)},
             {"step", number(&s.step)},
             {"curvature_steps", number(&s.curvature_steps)},
             {"curve_penalty", number(&s.curve_penalty)},
             {"switch_penalty", number(&s.switch_penalty)},
             {"heuristic_weight", number(&s.heuristic_weight)},
             {"escalate_every", number(&s.escalate_every)},
             {"escalate_factor", number(&s.escalate_factor)},
             {"max_heuristic_weight", number(&s.max_heuristic_weight)},
             {"analytic_every", number(&s.analytic_every)},
             {"max_expansions", number(&s.max_expansions)},
             {"time_budget", number(&s.time_budget)},
             {"enclosure_check_after", number(&s.enclosure_check_after)},
             {"enclosure_budget", number(&s.enclosure_budget)},
             {"enclosure_recheck_after", number(&s.enclosure_recheck_after)},
             {"enclosure_recheck_budget", number(&s.enclosure_recheck_budget)},
             {"shortcut", boolean(&s.shortcut)},
             {"shortcut_checks", number(&s.shortcut_checks)},
             {"shortcut_passes", number(&s.shortcut_passes)},
             {"heuristic_cell", number(&s.heuristic_cell)},
             {"shortcut_gentle_factor", number(&s.shortcut_gentle_factor)},
             {"backward_after", number(&s.backward_after)},
             {"backward_budget", number(&s.backward_budget)},
             {"clearance", number(&s.clearance)},
             {"clearance_soft", number(&s.clearance_soft)},
             {"clearance_weight", number(&s.clearance_weight)},
             {"clearance_tight", number(&s.clearance_tight)},
             {"clearance_tight_weight", number(&s.clearance_tight_weight)},
             {"clearance_end_zone", number(&s.clearance_end_zone)},
             {"shot_patience", number(&s.shot_patience)}};
  SmootherParams& m = p.smoother;
  smoother_ = {{"mode", text(&mode_)},
               {"w_obstacle", number(&m.w_obstacle)},
               {"w_curvature", number(&m.w_curvature)},
               {"w_smoothness", number(&m.w_smoothness)},
               {"d_max", number(&m.d_max)},
               {"max_iterations", number(&m.max_iterations)},
               {"x_sat", number(&m.x_sat)},
               {"max_step", number(&m.max_step)},
               {"alpha", number(&m.alpha)},
               {"kbar_tolerance", number(&m.kbar_tolerance)},
               {"direction_length", number(&m.direction_length)}};
  planner = {{"search", section(&search_)},
             {"smoother", section(&smoother_)},
             {"smooth", boolean(&p.smooth)},
             {"kappa_margin", number(&p.kappa_margin)},
             {"smoother_kappa_margin", number(&p.smoother_kappa_margin)},
             {"path_spacing", number(&p.path_spacing)},
             {"lead_length", number(&p.lead_length)},
             {"collision_margin", number(&p.collision_margin)},
             {"validation_margin", number(&p.validation_margin)},
             {"max_heading_error", number(&p.max_heading_error)},
             {"tight_retry", boolean(&p.tight_retry)},
             {"normal_share", number(&p.normal_share)},
             {"clearance_compare", boolean(&p.clearance_compare)},
             {"clearance_compare_density", number(&p.clearance_compare_density)},
             {"clearance_compare_gain", number(&p.clearance_compare_gain)},
             {"clearance_compare_time", number(&p.clearance_compare_time)},
             {"clearance_compare_max", number(&p.clearance_compare_max)},
             {"final_retry", boolean(&p.final_retry)},
             {"final_margin", number(&p.final_margin)},
             {"retry_clearance_cost", boolean(&p.retry_clearance_cost)},
             {"repair_margin", number(&p.repair_margin)},
             {"repair_window", number(&p.repair_window)},
             {"repair_end_zone", number(&p.repair_end_zone)},
             {"repair_extra", number(&p.repair_extra)},
             {"repair_time", number(&p.repair_time)},
             {"repair_time_max", number(&p.repair_time_max)},
             {"enclosure_erosion", number(&p.enclosure_erosion)},
             {"tight_margin", number(&p.tight_margin)},
             {"tight_step", number(&p.tight_step)},
             {"tight_heading_bins", number(&p.tight_heading_bins)},
             {"tight_kappa_margin", number(&p.tight_kappa_margin)},
             {"fallback", boolean(&p.fallback)}};
}

bool PlannerParamFields::finish(std::string* error) {
  if (!parse_smoother_mode(mode_, &params_->smoother.mode)) {
    *error = "key 'planner.smoother.mode': expected original, original_wk1 or proposed, got '" +
             mode_ + "'";
    return false;
  }
  std::string verr;
  if (!validate(*params_, &verr)) {
    // validate() names robot.* for the robot and search.* / smoother.* / top-level keys for
    // the planner: map them onto the YAML keys ("<key> <what is wrong>").
    const auto sp = verr.find(' ');
    const std::string key = verr.substr(0, sp);
    const std::string rest = sp == std::string::npos ? "" : verr.substr(sp);
    *error = "key '" + (key.rfind("robot.", 0) == 0 ? key : "planner." + key) + "'" + rest;
    return false;
  }
  return true;
}

bool parse_vehicle_profile(const std::string& yaml_text, VehicleProfile* profile,
                           std::string* error) {
  VehicleProfile v = *profile;
  PlannerParamFields fields(&v.params);
  const std::map<std::string, Setter> top{{"name", text(&v.name)},
                                          {"description", text(&v.description)},
                                          {"robot", section(&fields.robot)},
                                          {"planner", section(&fields.planner)}};
  if (!parse_text(yaml_text, top, error) || !fields.finish(error)) return false;
  *profile = std::move(v);
  return true;
}

bool load_vehicle_profile(const std::string& path, VehicleProfile* profile, std::string* error) {
  return load_file(
      path,
      [profile](const std::string& text, std::string* err) {
        return parse_vehicle_profile(text, profile, err);
      },
      error);
}

}  // namespace ffrs::io
