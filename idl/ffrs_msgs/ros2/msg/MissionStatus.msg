# ffrs_msgs/MissionStatus: the ROS 2 side of idl/ffrs_msgs/msg/MissionStatus.idl.
# state: 0 accepted, 1 planning, 2 planned, 3 rejected, 4 superseded
std_msgs/Header header
string mission_id
uint8 state
string state_name
string reason
float64 plan_ms            # [ms] whole mission plan
float64 shooter_length     # [m]
float64 hose_length_route  # [m] hose robot's route to the target
float64 rollback_length    # [m]
float64 hose_used          # [m] laid hose including slack
