# A peer on the ROS network that publishes arbitrary bytes as messages of a given type, as any
# node on the master can (Debian's python3-rospy): for the tests of malformed frames
# (tests/bridge/ros_node_test.cc). Waits for a subscriber, publishes each frame body in turn (in
# one TCPROS connection, so in order), then stays until stopped.
# Usage: /usr/bin/python3 raw_publisher.py TOPIC TYPE MD5 HEX [HEX ...]
import sys
import time

import genpy
import rospy

topic, data_type, md5 = sys.argv[1:4]
frames = [bytes.fromhex(frame) for frame in sys.argv[4:]]


class Raw(genpy.Message):
    """Any bytes, sent as a message of `data_type`."""
    _type = data_type
    _md5sum = md5
    _has_header = False  # rospy must not write a sequence number into the bytes
    _full_text = ""
    __slots__ = ["frame"]
    _slot_types = ["uint8[]"]

    def __init__(self, frame=b""):
        self.frame = frame

    def serialize(self, buff):
        buff.write(self.frame)

    def deserialize(self, str_):
        self.frame = str_
        return self


rospy.init_node("conchrc_raw_publisher", anonymous=True)
publisher = rospy.Publisher(topic, Raw, queue_size=len(frames) + 1)
while publisher.get_num_connections() == 0 and not rospy.is_shutdown():
    time.sleep(0.05)
for frame in frames:
    publisher.publish(Raw(frame))
rospy.spin()
