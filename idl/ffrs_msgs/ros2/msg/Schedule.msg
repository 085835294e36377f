# ffrs_msgs/Schedule: the ROS 2 side of idl/ffrs_msgs/msg/Schedule.idl.
std_msgs/Header header
string mission_id
float64 hose_start_delay  # [s]
ScheduleSample[] samples
