# Baxter joint command (velocity mode: re-sent faster than the robot's command timeout).
# Fields and constants from robot-facts.md, "ROS 1 message definitions" (baxter_core_msgs).
int32 mode
float64[] command
string[] names

int32 POSITION_MODE=1
int32 VELOCITY_MODE=2
int32 TORQUE_MODE=3
int32 RAW_POSITION_MODE=4
