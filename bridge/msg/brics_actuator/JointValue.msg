# One joint's value with its unit; the youBot driver drops a value whose unit does not match
# (robot-facts.md, "ROS 1 message definitions").
time timeStamp
string joint_uri
string unit
float64 value
