# ffrs_msgs/Mission: the ROS 2 side of idl/ffrs_msgs/msg/Mission.idl. Headquarters' order for
# the water-shooting / hose-extension pair; the robots' start poses come from their pose topics.
string mission_id
string shooter_id
string hose_id
geometry_msgs/PoseStamped target        # where the shooter stands, cannon heading
geometry_msgs/PoseStamped water_source  # hydrant (orientation may be unset)
bool water_source_has_heading
float64 hose_length    # [m], 0: 300
float64 gap_min        # [m] following gap along the route, 0: default
float64 gap_max        # [m], 0: default
float64 shooter_speed  # [m/s], 0: default
float64 hose_speed     # [m/s], 0: default
bool has_fire          # true: the coordinator chooses the shooting pose, target is ignored
Fire fire
string pair_id         # the robot pair to send; "": the coordinator assigns a free pair
