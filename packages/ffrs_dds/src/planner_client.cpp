#include "ffrs_dds/planner_client.hpp"

#include "ffrs_interfaces/topics.hpp"
#include "ffrs_msgs/msg/PlanRequest.h"
#include "ffrs_msgs/msg/PlanStatus.h"
#include "nav_msgs/msg/OccupancyGrid.h"

namespace ffrs::dds {

PlannerEndpoints planner_endpoints(Participant& p, const std::string& prefix, int planners,
                                   double timeout_s) {
  namespace t = ffrs::topics;
  PlannerEndpoints e;
  e.status = p.reader(&ffrs_msgs_msg_dds__PlanStatus__desc, ros_topic(prefix, t::kPlanStatus.name),
                      t::kPlanStatus.profile);
  e.map = p.writer(&nav_msgs_msg_dds__OccupancyGrid__desc, ros_topic(prefix, t::kMap.name),
                   t::kMap.profile);
  e.request = p.writer(&ffrs_msgs_msg_dds__PlanRequest__desc,
                       ros_topic(prefix, t::kPlanRequest.name), t::kPlanRequest.profile);
  if (!wait_for_writers(e.status, planners, timeout_s) ||
      !wait_for_readers(e.request, planners, timeout_s) ||
      !wait_for_readers(e.map, planners, timeout_s))
    throw DdsError("the planner did not come up on prefix '" + prefix + "' within " +
                   std::to_string(timeout_s) + " s");
  return e;
}

}  // namespace ffrs::dds
