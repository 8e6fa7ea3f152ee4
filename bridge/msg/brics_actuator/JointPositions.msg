# youBot arm or gripper positions (robot-facts.md, "ROS 1 message definitions").
Poison poisonStamp
JointValue[] positions
