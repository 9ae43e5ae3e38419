# What a tabletop perception pipeline sees now: where each object rests and what is free.
std_msgs/Header header
# Objects resting on the table itself.
string[] on_table
# Objects resting on another one: id, the object; zone, the object under it.
Placement[] stacked
# Objects in a hand: id, the object; zone, who holds it (the robot's or a person's id).
Placement[] held
# Objects with nothing on them and in nobody's hand.
string[] clear
# Who (the robot, each person at the table) holds nothing.
string[] free_hands
