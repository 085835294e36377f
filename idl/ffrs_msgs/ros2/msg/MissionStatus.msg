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
bool has_shooting_pose          # a fire mission that chose a pose
geometry_msgs/Pose shooting_pose  # the shooter's chosen rear-axle pose
float64 time_to_water           # [s] approach + rollback of the plan
bool has_fire                # a fire mission: the fields below are set
Fire fire
float64 robot_zone_radius    # [m] radiant flux above the robots' limit inside
float64 hose_zone_radius     # [m] radiant flux above the hose's limit inside
ShootingCandidate[] candidates  # final status only
string pair_id            # the pair the mission is assigned to ("": none)
uint32 revision           # plan revision: 1 the first plan, +1 per published replan; 0 none
string revision_reason    # why the current revision was planned
float64 shooter_progress   # [m] along the shooter's route (projection of its pose)
float64 shooter_deviation  # [m] of the shooter's pose from its route
float64 hose_progress      # [m] along the hose robot's route, or its rollback
float64 hose_deviation     # [m] of the hose robot's pose from that route
bool hose_on_rollback      # the hose robot is past its route, on the rollback
