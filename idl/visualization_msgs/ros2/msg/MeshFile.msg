# visualization_msgs/MeshFile (ROS 2 Humble): an embedded mesh file.
string filename
uint8[] data
