# Reads a ROS bag with ROS's own reader (Debian's python3-rosbag) and prints what the tests check,
# as JSON: per topic its type and message count, the messages' data fields in order, and whether
# the times are in order. Usage: /usr/bin/python3 bag_reader.py BAG
import json
import sys

import rosbag

with rosbag.Bag(sys.argv[1]) as bag:
    info = bag.get_type_and_topic_info()
    topics = {name: {"type": t.msg_type, "count": t.message_count}
              for name, t in info.topics.items()}
    data = {}
    times = []
    for topic, message, time in bag.read_messages():
        times.append(time.to_nsec())
        if hasattr(message, "data"):
            data.setdefault(topic, []).append(message.data)
    print(json.dumps({"topics": topics, "data": data, "messages": len(times),
                      "ordered": times == sorted(times), "chunks": bag._chunk_count
                      if hasattr(bag, "_chunk_count") else len(bag._chunks)}))
