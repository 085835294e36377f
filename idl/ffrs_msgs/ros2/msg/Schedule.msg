# ffrs_msgs/Schedule: the ROS 2 side of idl/ffrs_msgs/msg/Schedule.idl.
std_msgs/Header header
string mission_id
float64 hose_start_delay  # [s]
ScheduleSample[] samples
string pair_id     # the pair of the mission
uint32 revision    # plan revision (MissionStatus.revision)
