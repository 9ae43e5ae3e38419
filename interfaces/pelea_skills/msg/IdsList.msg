# The ids of what a perception pipeline tracks now (persons, faces), as ROS4HRI's hri_msgs/IdsList.
std_msgs/Header header
string[] ids
