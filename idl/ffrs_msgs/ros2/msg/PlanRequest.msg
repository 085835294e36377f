# ffrs_msgs/PlanRequest: the ROS 2 side of idl/ffrs_msgs/msg/PlanRequest.idl (same fields, same
# order). Build it in a ROS 2 workspace as package ffrs_msgs to publish requests from ROS 2.
string request_id
string robot_id
bool has_start
geometry_msgs/PoseStamped start
geometry_msgs/PoseStamped goal
string smoother
float64 time_budget
