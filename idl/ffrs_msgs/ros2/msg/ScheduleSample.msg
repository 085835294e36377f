# ffrs_msgs/ScheduleSample: the ROS 2 side of ScheduleSample_ in idl/ffrs_msgs/msg/Schedule.idl.
float64 t          # [s] from mission start
float64 s_shooter  # [m] arc length along the shooter's route
float64 s_hose     # [m] arc length along the hose robot's route
float64 gap        # [m] along the route
