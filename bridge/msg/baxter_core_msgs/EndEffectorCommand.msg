# Baxter end-effector (gripper) command; args is JSON, e.g. {"position": 0..100} for go.
# Fields and constants from robot-facts.md, "ROS 1 message definitions" (baxter_core_msgs).
uint32 id
string command
string CMD_NO_OP=no_op
string CMD_SET=set
string CMD_CONFIGURE=configure
string CMD_REBOOT=reboot
string CMD_RESET=reset
string CMD_CALIBRATE=calibrate
string CMD_CLEAR_CALIBRATION=clear_calibration
string CMD_PREPARE_TO_GRIP=prepare_to_grip
string CMD_GRIP=grip
string CMD_RELEASE=release
string CMD_GO=go
string CMD_STOP=stop
string args
string sender
uint32 sequence
