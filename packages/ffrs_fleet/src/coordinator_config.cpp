#include "ffrs_fleet/coordinator_config.hpp"

#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <utility>
#include <vector>

#include "ffrs_dds/yaml_fields.hpp"
#include "ffrs_io/vehicle_profile.hpp"

namespace ffrs::fleet {

namespace {

using dds::yaml::Setter;

/// The keys of one robot section: inline geometry, or `profile` naming a vehicle profile.
struct RobotSection {
  RobotModel* robot = nullptr;
  std::string profile;
  bool inline_keys = false;  ///< one of length, width, rear_overhang, kappa_max was given
  std::map<std::string, Setter> fields;

  explicit RobotSection(RobotModel* r) : robot(r) {
    using namespace dds::yaml;
    auto marked = [this](Setter s) -> Setter {
      return [this, s](const YAML::Node& n, const std::string& key, std::string* err) {
        inline_keys = true;
        return s(n, key, err);
      };
    };
    fields = {{"length", marked(number(&r->footprint.length))},
              {"width", marked(number(&r->footprint.width))},
              {"rear_overhang", marked(number(&r->footprint.rear_overhang))},
              {"kappa_max", marked(number(&r->kappa_max))},
              {"profile", text(&profile)}};
  }
  RobotSection(const RobotSection&) = delete;
  RobotSection& operator=(const RobotSection&) = delete;

  /// Loads the profile, when one was named, into the robot model.
  bool finish(const char* name, const std::string& base_dir, std::string* error) {
    if (profile.empty()) return true;
    const std::string key = std::string("key '") + name + ".profile': ";
    if (inline_keys) {
      *error = key +
               "give either a profile or the inline keys (length, width, rear_overhang, "
               "kappa_max), not both";
      return false;
    }
    std::filesystem::path file(profile);
    if (file.is_relative() && !base_dir.empty()) file = std::filesystem::path(base_dir) / file;
    io::VehicleProfile vp;
    vp.params.robot = *robot;
    std::string err;
    if (!io::load_vehicle_profile(file.string(), &vp, &err)) {
      *error = key + err;
      return false;
    }
    *robot = vp.params.robot;
    return true;
  }
};

bool fail(std::string* error, const std::string& why) {
  *error = why;
  return false;
}

/// An angle given in degrees in the YAML, stored in radians.
Setter degrees(double* rad) {
  return [rad](const YAML::Node& n, const std::string& key, std::string* err) {
    double deg = 0.0;
    if (!dds::yaml::number(&deg)(n, key, err)) return false;
    if (!std::isfinite(deg)) return fail(err, "key '" + key + "': expected a finite angle [deg]");
    *rad = deg * kPi / 180.0;
    return true;
  };
}

/// A list of angles in degrees ([0, -30, 30]), stored in radians.
Setter degree_list(std::vector<double>* rad) {
  return [rad](const YAML::Node& n, const std::string& key, std::string* err) {
    const std::string expected = "key '" + key + "': expected a list of finite angles [deg]";
    if (!n.IsSequence()) return fail(err, expected);
    std::vector<double> out;
    for (const YAML::Node& item : n) {
      double deg = 0.0;
      if (!dds::yaml::number(&deg)(item, key, err) || !std::isfinite(deg))
        return fail(err, expected);
      out.push_back(deg * kPi / 180.0);
    }
    *rad = std::move(out);
    return true;
  };
}

/// The angle keys of the fire section, checked in the units they are written in.
bool check_fire_angles(const coordinator::FireParams& f, std::string* error) {
  const double deg = 180.0 / kPi;
  if (!(f.yaw_range > 0 && f.yaw_range * deg <= 180.0 + 1e-9))
    return fail(error, "key 'fire.yaw_range_deg': must be in (0, 180] deg");
  if (!(f.downwind_half_angle >= 0 && f.downwind_half_angle * deg < 180.0))
    return fail(error, "key 'fire.downwind_half_angle_deg': must be in [0, 180) deg");
  if (!(f.bearing_step * deg >= 0.5 - 1e-9 && f.bearing_step * deg <= 180.0 + 1e-9))
    return fail(error, "key 'fire.bearing_step_deg': must be in [0.5, 180] deg");
  if (f.heading_offsets.empty() || f.heading_offsets.size() > 16)
    return fail(error, "key 'fire.heading_offsets_deg': 1 to 16 angles");
  for (double o : f.heading_offsets)
    if (!(std::abs(o) * deg <= 180.0 + 1e-9))
      return fail(error, "key 'fire.heading_offsets_deg': every angle must be in [-180, 180] deg");
  return true;
}

}  // namespace

bool parse_coordinator_config(const std::string& yaml_text, CoordinatorConfig* cfg,
                              std::string* error, const std::string& base_dir) {
  using namespace dds::yaml;
  auto& m = cfg->mission;
  auto& t = cfg->topics;
  const std::map<std::string, Setter> security_f{{"keystore", text(&cfg->security.keystore)},
                                                 {"identity", text(&cfg->security.identity)}};
  const std::map<std::string, Setter> dds_f{{"domain_id", number(&cfg->domain_id)},
                                            {"topic_prefix", text(&cfg->topic_prefix)},
                                            {"map_wait", number(&cfg->map_wait)},
                                            {"security", section(&security_f)}};
  const std::map<std::string, Setter> topic_f{{"mission", text(&t.mission)},
                                              {"mission_status", text(&t.mission_status)},
                                              {"schedule", text(&t.schedule)},
                                              {"map", text(&t.map)},
                                              {"shooter_pose", text(&t.shooter_pose)},
                                              {"hose_pose", text(&t.hose_pose)},
                                              {"shooter_plan", text(&t.shooter_plan)},
                                              {"hose_plan", text(&t.hose_plan)},
                                              {"rollback_plan", text(&t.rollback_plan)},
                                              {"laid_hose", text(&t.laid_hose)},
                                              {"hazard_zones", text(&t.hazard_zones)}};
  RobotSection shooter(&m.shooter_robot), hose(&m.hose_robot);
  const std::map<std::string, Setter> mission_f{
      {"hose_end_slack", number(&m.hose_end_slack)},
      {"source_tolerance", number(&m.source_tolerance)},
      {"source_headings", number(&m.source_headings)},
      {"gap_margin", number(&m.gap_margin)},
      {"robot_clearance", number(&m.robot_clearance)},
      {"schedule_dt", number(&m.schedule_dt)},
      {"mission_time_budget", number(&m.mission_time_budget)},
      {"rollback_time_budget", number(&m.rollback_time_budget)}};
  auto& fp = m.fire;
  const std::map<std::string, Setter> fire_f{
      {"range_min", number(&fp.range_min)},
      {"range_max", number(&fp.range_max)},
      {"yaw_range_deg", degrees(&fp.yaw_range)},
      {"cannon_offset", number(&fp.cannon_offset)},
      {"radiant_fraction", number(&fp.radiant_fraction)},
      {"hrr_per_area", number(&fp.hrr_per_area)},
      {"robot_heat_limit", number(&fp.robot_heat_limit)},
      {"hose_heat_limit", number(&fp.hose_heat_limit)},
      {"wind_min_speed", number(&fp.wind_min_speed)},
      {"downwind_half_angle_deg", degrees(&fp.downwind_half_angle)},
      {"los_margin", number(&fp.los_margin)},
      {"ring_step", number(&fp.ring_step)},
      {"bearing_step_deg", degrees(&fp.bearing_step)},
      {"heading_offsets_deg", degree_list(&fp.heading_offsets)},
      {"heat_weight", number(&fp.heat_weight)},
      {"wind_weight", number(&fp.wind_weight)},
      {"max_full_plans", number(&fp.max_full_plans)},
      {"bound_scale", number(&fp.bound_scale)},
      {"candidate_time_budget", number(&fp.candidate_time_budget)},
      {"time_budget", number(&fp.time_budget)},
      {"improve_time_budget", number(&fp.improve_time_budget)},
      {"exhaustive", boolean(&fp.exhaustive)}};
  YAML::Node pairs_node;
  // Start from the values in `cfg`: a later parse (the command line's) keeps them.
  std::string objective =
      cfg->fleet.objective == coordinator::AssignObjective::kWorst ? "worst" : "total";
  std::string pose_type = cfg->pose_with_covariance ? "PoseWithCovarianceStamped" : "PoseStamped";
  auto& fl = cfg->fleet;
  const std::map<std::string, Setter> fleet_f{{"hose_keepout", number(&fl.hose_keepout)},
                                              {"parked_inflation", number(&fl.parked_inflation)},
                                              {"deviation_limit", number(&fl.deviation_limit)},
                                              {"progress_period", number(&cfg->progress_period)},
                                              {"objective", text(&objective)},
                                              {"pose_type", text(&pose_type)}};
  const std::map<std::string, Setter> top{
      {"dds", section(&dds_f)},
      {"topics", section(&topic_f)},
      {"frame_id", text(&cfg->frame_id)},
      {"shooter", section(&shooter.fields)},
      {"hose", section(&hose.fields)},
      {"mission", section(&mission_f)},
      {"fire", section(&fire_f)},
      {"state_file", text(&cfg->state_file)},
      {"mission_retention", number(&cfg->mission_retention)},
      {"fleet", section(&fleet_f)},
      {"pairs", [&pairs_node](const YAML::Node& n, const std::string& key, std::string* e) {
         if (!n.IsSequence() || n.size() == 0)
           return fail(e, "key '" + key + "': expected a list of pairs");
         pairs_node = n;
         return true;
       }}};
  std::string err;
  try {
    const YAML::Node root = YAML::Load(yaml_text);
    if (!root.IsNull() && !read_map(root, "", top, &err)) return fail(error, err);
  } catch (const YAML::Exception& e) {
    return fail(error, std::string("YAML syntax: ") + e.what());
  }
  if (cfg->domain_id < 0 || cfg->domain_id > 232)
    return fail(error, "key 'dds.domain_id': must be in [0, 232]");
  if (!(cfg->map_wait >= 0 && cfg->map_wait <= 600))
    return fail(error, "key 'dds.map_wait': must be in [0, 600] s");
  if (cfg->mission_retention < 1 || cfg->mission_retention > 1'000'000)
    return fail(error, "key 'mission_retention': must be in [1, 1000000] missions");
  if (!dds::validate_security_config(cfg->security, "dds.security", error)) return false;
  const std::pair<const char*, const std::string*> names[] = {
      {"topics.mission", &t.mission},
      {"topics.mission_status", &t.mission_status},
      {"topics.schedule", &t.schedule},
      {"topics.map", &t.map},
      {"topics.shooter_pose", &t.shooter_pose},
      {"topics.hose_pose", &t.hose_pose},
      {"topics.shooter_plan", &t.shooter_plan},
      {"topics.hose_plan", &t.hose_plan},
      {"topics.rollback_plan", &t.rollback_plan},
      {"topics.laid_hose", &t.laid_hose},
      {"topics.hazard_zones", &t.hazard_zones}};
  for (const auto& [key, val] : names) {
    if (!valid_topic_name(*val))
      return fail(error,
                  std::string("key '") + key + "': '" + *val + "' is not a valid topic name");
  }
  if (!shooter.finish("shooter", base_dir, error) || !hose.finish("hose", base_dir, error))
    return false;
  for (const auto& [name, robot] :
       {std::pair<const char*, const RobotModel*>{"shooter", &m.shooter_robot},
        {"hose", &m.hose_robot}}) {
    std::string rerr;
    if (!validate(*robot, &rerr)) {
      // "robot.length must be > 0" -> "key 'shooter.length' must be > 0"
      *error = "key '" + std::string(name) + "." + rerr.substr(6);
      const auto sp = error->find(' ', 5);
      if (sp != std::string::npos) error->insert(sp, "'");
      return false;
    }
  }
  std::string merr;
  if (!coordinator::validate(m, &merr)) return fail(error, "mission: " + merr);
  if (!check_fire_angles(fp, error)) return false;
  if (pose_type != "PoseStamped" && pose_type != "PoseWithCovarianceStamped")
    return fail(error, "key 'fleet.pose_type': 'PoseStamped' or 'PoseWithCovarianceStamped'");
  cfg->pose_with_covariance = pose_type == "PoseWithCovarianceStamped";
  if (objective != "total" && objective != "worst")
    return fail(error, "key 'fleet.objective': 'total' or 'worst'");
  fl.objective = objective == "worst" ? coordinator::AssignObjective::kWorst
                                      : coordinator::AssignObjective::kTotal;
  if (!coordinator::validate(fl, &merr)) return fail(error, "key 'fleet." + merr);
  if (!(cfg->progress_period >= 0 && cfg->progress_period <= 3600))
    return fail(error, "key 'fleet.progress_period': must be in [0, 3600] s");
  if (pairs_node.IsSequence()) {
    std::vector<PairConfig> pairs;
    for (std::size_t k = 0; k < pairs_node.size(); ++k) {
      const std::string at = "pairs[" + std::to_string(k) + "]";
      PairConfig pc;
      pc.spec.shooter_robot = m.shooter_robot;  // the top-level robots are the defaults
      pc.spec.hose_robot = m.hose_robot;
      RobotSection ps(&pc.spec.shooter_robot), ph(&pc.spec.hose_robot);
      ps.fields["id"] = text(&pc.spec.shooter_id);
      ph.fields["id"] = text(&pc.spec.hose_id);
      const std::map<std::string, Setter> pair_f{{"id", text(&pc.spec.id)},
                                                 {"shooter", section(&ps.fields)},
                                                 {"hose", section(&ph.fields)}};
      if (!pairs_node[k].IsMap()) return fail(error, "key '" + at + "': expected a map");
      if (!read_map(pairs_node[k], at, pair_f, &err)) return fail(error, err);
      if (!ps.finish((at + ".shooter").c_str(), base_dir, error) ||
          !ph.finish((at + ".hose").c_str(), base_dir, error))
        return false;
      for (const auto& [name, robot] :
           {std::pair<std::string, const RobotModel*>{at + ".shooter", &pc.spec.shooter_robot},
            {at + ".hose", &pc.spec.hose_robot}}) {
        std::string rerr;
        if (!validate(*robot, &rerr)) return fail(error, "key '" + name + "': " + rerr);
      }
      for (const auto& [name, id] : {std::pair<const char*, std::string*>{"id", &pc.spec.id},
                                     {"shooter.id", &pc.spec.shooter_id},
                                     {"hose.id", &pc.spec.hose_id}}) {
        if (id->empty() || id->size() > 64 || !valid_topic_name(*id + "/pose"))
          return fail(error, "key '" + at + "." + name +
                                 "': a non-empty name of at most 64 bytes that forms a valid "
                                 "topic name ('" +
                                 *id + "')");
      }
      if (pc.spec.shooter_id == pc.spec.hose_id)
        return fail(error, "key '" + at + "': the shooter and the hose robot need different ids");
      pc.topics = {pc.spec.shooter_id + "/pose",
                   pc.spec.hose_id + "/pose",
                   pc.spec.shooter_id + "/plan",
                   pc.spec.hose_id + "/plan",
                   pc.spec.hose_id + "/rollback_plan",
                   pc.spec.hose_id + "/laid_hose",
                   pc.spec.id + "/schedule"};
      for (const PairConfig& o : pairs) {
        if (o.spec.id == pc.spec.id)
          return fail(error, "key '" + at + ".id': '" + pc.spec.id + "' is used by another pair");
        for (const std::string* a : {&pc.spec.shooter_id, &pc.spec.hose_id})
          if (*a == o.spec.shooter_id || *a == o.spec.hose_id)
            return fail(error, "key '" + at + "': robot id '" + *a + "' is used by another pair");
      }
      pairs.push_back(std::move(pc));
    }
    if (pairs.size() > 16) return fail(error, "key 'pairs': at most 16 pairs");
    cfg->pairs = std::move(pairs);
    cfg->pairs_listed = true;
  } else if (!cfg->pairs_listed) {
    PairConfig pc;
    pc.spec = {"pair1", "shooter", "hose", m.shooter_robot, m.hose_robot};
    pc.topics = {t.shooter_pose,  t.hose_pose, t.shooter_plan, t.hose_plan,
                 t.rollback_plan, t.laid_hose, t.schedule};
    cfg->pairs = {std::move(pc)};
  }
  // The remaining fire keys are named as in the YAML ("fire.range_min, range_max: ...").
  if (!coordinator::validate(fp, &merr)) return fail(error, "key " + merr);
  return true;
}

bool load_coordinator_config(const std::string& path, CoordinatorConfig* cfg, std::string* error) {
  const std::string dir = std::filesystem::path(path).parent_path().string();
  return dds::yaml::load_file(
      path,
      [cfg, &dir](const std::string& text, std::string* err) {
        return parse_coordinator_config(text, cfg, err, dir.empty() ? "." : dir);
      },
      error);
}

}  // namespace ffrs::fleet
