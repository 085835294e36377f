#include "ffrs_fleet/mission_intake.hpp"

#include "ffrs_dds/convert.hpp"
#include "ffrs_fleet/state_store.hpp"

namespace ffrs::fleet {

MissionIntake mission_request_from_msg(const ffrs_msgs_msg_dds__Mission_& msg,
                                       const std::string& frame_id) {
  MissionIntake in;
  in.id = msg.mission_id && msg.mission_id[0] ? std::string(msg.mission_id) : "mission";
  in.status_id = in.id;
  if (in.id.size() > kMaxMissionIdLength || in.id.find_first_of("\r\n") != std::string::npos) {
    in.status_id = in.id.substr(0, 64) + "...";
    in.reason = "mission_id is " + std::to_string(in.id.size()) +
                " bytes or has line breaks; the limit is " + std::to_string(kMaxMissionIdLength) +
                " bytes on one line";
    return in;
  }
  in.pair_id = msg.pair_id ? std::string(msg.pair_id) : std::string();
  if (in.pair_id.size() > 64 || in.pair_id.find_first_of("\r\n") != std::string::npos) {
    in.reason = "invalid request: pair_id is " + std::to_string(in.pair_id.size()) +
                " bytes or has line breaks; the limit is 64 bytes on one line";
    in.pair_id.clear();
    return in;
  }
  const auto f = dds::mission_from_msg(msg, frame_id, &in.reason);
  if (!f) return in;
  coordinator::MissionRequest rq;
  rq.mission_id = in.id;
  rq.target = f->target;
  if (f->has_fire) {
    coordinator::Fire fire;
    fire.center = f->fire.center;
    fire.radius = f->fire.radius;
    fire.heat_release_rate = f->fire.heat_release_rate;
    fire.wind_direction = f->fire.wind_direction;
    fire.wind_speed = f->fire.wind_speed;
    if (!coordinator::validate(fire, &in.reason)) return in;  // "invalid fire: ..."
    rq.fire = fire;
  }
  rq.water_source = f->water_source;
  rq.water_source_has_heading = f->water_source_has_heading;
  rq.water_source_yaw = f->water_source_yaw;
  // A 0 in the message keeps the request's default (ffrs_msgs/Mission).
  const std::pair<double, double*> numbers[] = {{f->hose_length, &rq.hose_length},
                                                {f->gap_min, &rq.gap_min},
                                                {f->gap_max, &rq.gap_max},
                                                {f->shooter_speed, &rq.shooter_speed},
                                                {f->hose_speed, &rq.hose_speed}};
  for (const auto& [given, field] : numbers)
    if (given > 0) *field = given;
  if (!coordinator::validate(rq, &in.reason)) return in;
  in.reason.clear();
  in.request = std::move(rq);
  return in;
}

}  // namespace ffrs::fleet
