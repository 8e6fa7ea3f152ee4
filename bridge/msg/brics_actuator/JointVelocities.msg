# youBot arm velocities, unit "s^-1 rad" (robot-facts.md, "ROS 1 message definitions").
Poison poisonStamp
JointValue[] velocities
