#include "ffrs_dds/planner_config.hpp"

#include "ffrs_dds/yaml_fields.hpp"

#include <yaml-cpp/yaml.h>

#include <fstream>
#include <functional>
#include <map>
#include <sstream>

namespace ffrs::dds {
using namespace yaml;

bool parse_planner_config(const std::string& yaml_text, PlannerNodeConfig* cfg,
                          std::string* error) {
  std::string err;
  double max_memory_mib = static_cast<double>(cfg->map_limits.max_memory) / (1 << 20);
  std::string smoother_mode = to_string(cfg->planner.smoother.mode);
  std::string pose_type = cfg->robot_pose_type == PoseType::kPoseStamped
                              ? "PoseStamped"
                              : "PoseWithCovarianceStamped";
  PlannerParams& p = cfg->planner;
  const std::map<std::string, Setter> dds_fields{
      {"domain_id", number(&cfg->domain_id)}, {"topic_prefix", text(&cfg->topic_prefix)}};
  const std::map<std::string, Setter> topic_fields{
      {"map", text(&cfg->topics.map)},
      {"goal", text(&cfg->topics.goal)},
      {"robot_pose", text(&cfg->topics.robot_pose)},
      {"robot_pose_type", text(&pose_type)},
      {"plan_request", text(&cfg->topics.plan_request)},
      {"plan", text(&cfg->topics.plan)},
      {"plan_status", text(&cfg->topics.plan_status)}};
  const std::map<std::string, Setter> qos_fields{
      {"map", qos_block(&cfg->qos.map)},
      {"goal", qos_block(&cfg->qos.goal)},
      {"robot_pose", qos_block(&cfg->qos.robot_pose)},
      {"plan_request", qos_block(&cfg->qos.plan_request)},
      {"plan", qos_block(&cfg->qos.plan)},
      {"plan_status", qos_block(&cfg->qos.plan_status)}};
  const std::map<std::string, Setter> robot_fields{
      {"id", text(&cfg->robot_id)},
      {"frame_id", text(&cfg->frame_id)},
      {"length", number(&p.robot.footprint.length)},
      {"width", number(&p.robot.footprint.width)},
      {"rear_overhang", number(&p.robot.footprint.rear_overhang)},
      {"kappa_max", number(&p.robot.kappa_max)}};
  const std::map<std::string, Setter> limit_fields{
      {"max_cells", number(&cfg->map_limits.max_cells)},
      {"occupied_threshold", number(&cfg->map_limits.occupied_threshold)},
      {"max_memory_mib", number(&max_memory_mib)}};
  SearchParams& s = p.search;
  const std::map<std::string, Setter> search_fields{
      {"xy_resolution", number(&s.xy_resolution)},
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
      {"enclosure_budget", number(&s.enclosure_budget)}};
  SmootherParams& m = p.smoother;
  const std::map<std::string, Setter> smoother_fields{
      {"mode", text(&smoother_mode)},
      {"w_obstacle", number(&m.w_obstacle)},
      {"w_curvature", number(&m.w_curvature)},
      {"w_smoothness", number(&m.w_smoothness)},
      {"d_max", number(&m.d_max)},
      {"max_iterations", number(&m.max_iterations)},
      {"x_sat", number(&m.x_sat)},
      {"max_step", number(&m.max_step)},
      {"alpha", number(&m.alpha)}};
  const std::map<std::string, Setter> planner_fields{
      {"search", section(&search_fields)},
      {"smoother", section(&smoother_fields)},
      {"smooth", boolean(&p.smooth)},
      {"kappa_margin", number(&p.kappa_margin)},
      {"smoother_kappa_margin", number(&p.smoother_kappa_margin)},
      {"path_spacing", number(&p.path_spacing)},
      {"lead_length", number(&p.lead_length)},
      {"collision_margin", number(&p.collision_margin)},
      {"validation_margin", number(&p.validation_margin)},
      {"max_heading_error", number(&p.max_heading_error)},
      {"tight_retry", boolean(&p.tight_retry)},
      {"tight_margin", number(&p.tight_margin)},
      {"tight_step", number(&p.tight_step)},
      {"tight_kappa_margin", number(&p.tight_kappa_margin)},
      {"fallback", boolean(&p.fallback)}};
  const std::map<std::string, Setter> top{{"dds", section(&dds_fields)},
                                          {"topics", section(&topic_fields)},
                                          {"qos", section(&qos_fields)},
                                          {"robot", section(&robot_fields)},
                                          {"map_limits", section(&limit_fields)},
                                          {"planner", section(&planner_fields)}};
  try {
    const YAML::Node root = YAML::Load(yaml_text);
    if (root.IsNull()) return true;  // empty file: defaults
    if (!read_map(root, "", top, &err)) {
      *error = err;
      return false;
    }
  } catch (const YAML::Exception& e) {
    *error = std::string("YAML syntax: ") + e.what();
    return false;
  }
  if (!parse_smoother_mode(smoother_mode, &p.smoother.mode)) {
    *error = "key 'planner.smoother.mode': expected original or proposed, got '" + smoother_mode +
             "'";
    return false;
  }
  if (pose_type == "PoseStamped") {
    cfg->robot_pose_type = PoseType::kPoseStamped;
  } else if (pose_type == "PoseWithCovarianceStamped") {
    cfg->robot_pose_type = PoseType::kPoseWithCovarianceStamped;
  } else {
    *error = "key 'topics.robot_pose_type': expected PoseStamped or PoseWithCovarianceStamped";
    return false;
  }
  if (cfg->domain_id < 0 || cfg->domain_id > 232) {
    *error = "key 'dds.domain_id': must be in [0, 232]";
    return false;
  }
  if (!cfg->topic_prefix.empty() && !valid_topic_name(cfg->topic_prefix + "x")) {
    *error = "key 'dds.topic_prefix': letters, digits, '_' and '/' only, no leading '/'";
    return false;
  }
  const std::pair<const char*, const std::string*> names[] = {
      {"topics.map", &cfg->topics.map},
      {"topics.goal", &cfg->topics.goal},
      {"topics.robot_pose", &cfg->topics.robot_pose},
      {"topics.plan_request", &cfg->topics.plan_request},
      {"topics.plan", &cfg->topics.plan},
      {"topics.plan_status", &cfg->topics.plan_status}};
  for (const auto& [key, val] : names) {
    if (!valid_topic_name(*val)) {
      *error = std::string("key '") + key + "': '" + *val + "' is not a valid topic name";
      return false;
    }
  }
  if (cfg->map_limits.max_cells < 1 || cfg->map_limits.max_cells > 1'000'000'000) {
    *error = "key 'map_limits.max_cells': must be in [1, 1e9]";
    return false;
  }
  if (!(max_memory_mib >= 1 && max_memory_mib <= 1 << 20)) {
    *error = "key 'map_limits.max_memory_mib': must be in [1, 1048576] MiB";
    return false;
  }
  cfg->map_limits.max_memory = static_cast<std::int64_t>(max_memory_mib * (1 << 20));
  if (cfg->map_limits.occupied_threshold < 1 || cfg->map_limits.occupied_threshold > 100) {
    *error = "key 'map_limits.occupied_threshold': must be in [1, 100]";
    return false;
  }
  std::string verr;
  if (!validate(p, &verr)) {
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

bool load_planner_config(const std::string& path, PlannerNodeConfig* cfg, std::string* error) {
  return load_file(
      path, [cfg](const std::string& text, std::string* err) {
        return parse_planner_config(text, cfg, err);
      },
      error);
}

}  // namespace ffrs::dds
