// The ROS 1 serialization of the plain messages (bridge/ros_messages.h), decoded with bounds: the
// bytes of a TCPROS frame's body to a message and back, without ROS (issues 14 and 20).
//
// Why not roscpp's ros::serialization: its VectorSerializer resizes a vector to the frame's
// length prefix before checking it against the bytes left (and computes count * sizeof(T) in 32
// bits), so a 266-byte sensor_msgs/JointState from any node on the master made the bridge
// allocate 13.7 GB (found by fuzz/ros_wire_fuzz.cc; docs/reliability.md). Here every length
// prefix (strings, arrays, arrays of messages) is checked against the bytes left before anything
// is allocated: an array of N elements whose least wire size is s needs N * s <= left (in 64
// bits), so a decoded message never holds more than a small multiple of its frame's size. Bytes
// after the message's end are an error too. roscpp still carries the bytes (TCPROS);
// bridge/ros_node.cc subscribes and publishes with these functions instead of its serializers,
// under the ROS types' own data type, MD5 and definition.
//
// Layout: fields in the .msg order, little-endian, strings and arrays as a uint32 count then the
// elements, time as uint32 seconds and nanoseconds, bool as uint8, fixed arrays without a count.
// The wire fields a plain struct does not carry (Header.seq, Odometry's covariances) are read
// past when decoding and written as zeros when encoding (roscpp numbers seq itself on publish).
// Times: decoded as sec + 1e-9 * nsec (ros::Time::toSec); encoded as ros::Time(double) does,
// with 0 for unset (0 or less, NaN) and the largest ROS time for anything beyond it (where roscpp
// throws).
//
// Valid C++17 and C++20 (bridge/ros_node.cc, C++17, includes it).
#ifndef CONCHRC_BRIDGE_ROS_WIRE_H_
#define CONCHRC_BRIDGE_ROS_WIRE_H_

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "bridge/ros_messages.h"

namespace conchrc::bridge {

enum class WireFault {
  kTruncated,       // a fixed-size field or a length prefix runs past the frame's end
  kLengthTooLarge,  // a length prefix asks for more than the bytes left
  kTrailingBytes,   // bytes left after the message's last field
};

// Why a frame's bytes are not a message: what, where, and how many bytes.
struct WireError {
  WireFault fault = WireFault::kTruncated;
  std::string topic;  // the topic the bytes came in on (set by the subscription; "" otherwise)
  std::string type;   // the ROS data type, e.g. "sensor_msgs/JointState"
  std::string field;  // e.g. "name[3]", "header.frame_id", "velocities[2].unit"; "" if trailing
  std::size_t offset = 0;    // [byte] where the field (or the trailing bytes) starts
  std::uint64_t count = 0;   // the length prefix read (kLengthTooLarge)
  std::uint64_t needed = 0;  // [byte] what the field needs at least
  std::size_t left = 0;      // [byte] what is left at `offset` (after the prefix, for lengths)
  std::size_t size = 0;      // [byte] the whole frame body
};

// One line for a log: "sensor_msgs/JointState on /robot/joint_states: field position: length
// 1717922823 needs 13743382584 bytes at least, 113 left at byte 148 of 265".
std::string ToString(const WireError& error);

// The ROS data type of a plain message ("sensor_msgs/JointState").
template <typename Message>
const char* WireDataType();

// Decodes the body of one frame into `message` (replaced). nullopt when the bytes are exactly one
// message; otherwise the error (topic empty), and `message` holds what was read before it. Never
// throws (short of std::bad_alloc for a frame that is itself near the memory's size).
template <typename Message>
std::optional<WireError> DecodeWire(const std::uint8_t* bytes, std::size_t size, Message* message);

// The body of the frame that carries `message` (`bytes` replaced): equal, byte for byte, to what
// roscpp's serializer writes for the ROS message holding the same fields (tests/bridge).
template <typename Message>
void EncodeWire(const Message& message, std::vector<std::uint8_t>* bytes);

}  // namespace conchrc::bridge

#endif  // CONCHRC_BRIDGE_ROS_WIRE_H_
