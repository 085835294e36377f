# visualization_msgs/UVCoordinate (ROS 2 Humble): a texture coordinate, 0..1.
float32 u
float32 v
