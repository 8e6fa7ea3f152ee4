# brics_actuator poison stamp (robot-facts.md, "ROS 1 message definitions").
string originator
string description
float32 qos
