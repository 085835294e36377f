# tf2_msgs/TFMessage (ROS 2 Humble).
geometry_msgs/TransformStamped[] transforms
