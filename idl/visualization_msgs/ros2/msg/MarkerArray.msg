# visualization_msgs/MarkerArray (ROS 2 Humble).
Marker[] markers
