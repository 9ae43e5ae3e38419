# Who is where now, as a localisation or person-tracking pipeline reports it.
std_msgs/Header header
Placement[] placements
