// The bounded decoder of the ROS 1 wire format (bridge/ros_wire.h, issues 14 and 20): every
// message type cut at every byte, length prefixes far beyond the frame (the 266-byte JointState
// the wire fuzz target found asking roscpp for 13.7 GB), arrays of messages claiming more
// elements than the frame holds, bytes after the message. That valid messages are encoded
// exactly as roscpp does is tests/bridge/ros_wire_oracle_test.cc's (it needs roscpp, C++17).
#include "bridge/ros_wire.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <string>
#include <vector>

#include "bridge/ros_messages.h"
#include "wire_samples.h"

namespace conchrc::bridge {
namespace {

using Bytes = std::vector<std::uint8_t>;

// A frame body built by hand, field by field (little-endian, as on the wire).
struct Frame {
  Bytes bytes;
  Frame& U8(std::uint8_t value) {
    bytes.push_back(value);
    return *this;
  }
  Frame& U32(std::uint32_t value) {
    for (int i = 0; i < 4; ++i) bytes.push_back(static_cast<std::uint8_t>(value >> (8 * i)));
    return *this;
  }
  Frame& F64(double value) {
    std::uint8_t raw[8];
    std::memcpy(raw, &value, sizeof raw);
    bytes.insert(bytes.end(), raw, raw + 8);
    return *this;
  }
  Frame& Str(const std::string& text) {
    U32(static_cast<std::uint32_t>(text.size()));
    bytes.insert(bytes.end(), text.begin(), text.end());
    return *this;
  }
  Frame& Header(const std::string& frame_id) { return U32(3).U32(12).U32(500000000).Str(frame_id); }
};

template <typename Message>
Bytes Encoded(const Message& message) {
  Bytes bytes;
  EncodeWire(message, &bytes);
  return bytes;
}

template <typename Message>
std::optional<WireError> Decode(const Bytes& bytes, Message* message = nullptr) {
  Message scratch;
  return DecodeWire(bytes.data(), bytes.size(), message ? message : &scratch);
}

template <typename Message>
class WireTest : public ::testing::Test {};
using MessageTypes = ::testing::Types<ClockMsg, BoolMsg, StringMsg, JointStateMsg, JointCommandMsg,
                                      EndEffectorCommandMsg, EndEffectorStateMsg, HeadPanCommandMsg,
                                      TwistMsg, OdometryMsg, PoseStampedMsg, ImuMsg, ImageMsg,
                                      JointPositionsMsg, JointVelocitiesMsg>;
TYPED_TEST_SUITE(WireTest, MessageTypes);

// A message decodes from its own bytes and encodes back to them.
TYPED_TEST(WireTest, DecodesWhatItEncodes) {
  const Bytes bytes = Encoded(Sample<TypeParam>());
  TypeParam decoded;
  const std::optional<WireError> error = Decode(bytes, &decoded);
  ASSERT_FALSE(error) << ToString(*error);
  EXPECT_EQ(Encoded(decoded), bytes);
}

// Cut at any byte, a message is an error naming its type and the field that ran out; never a
// message, never a crash.
TYPED_TEST(WireTest, TruncatedAtEveryByteIsAnErrorNamingTheField) {
  const Bytes bytes = Encoded(Sample<TypeParam>());
  for (std::size_t size = 0; size < bytes.size(); ++size) {
    TypeParam decoded;
    const std::optional<WireError> error = DecodeWire(bytes.data(), size, &decoded);
    ASSERT_TRUE(error) << size << " of " << bytes.size() << " bytes decoded";
    EXPECT_NE(error->fault, WireFault::kTrailingBytes) << size;
    EXPECT_EQ(error->type, WireDataType<TypeParam>());
    EXPECT_FALSE(error->field.empty()) << size;
    EXPECT_EQ(error->size, size);
    EXPECT_LE(error->offset, size);
  }
}

// One byte more than the message is an error too (roscpp would ignore it).
TYPED_TEST(WireTest, TrailingBytesAreAnError) {
  Bytes bytes = Encoded(Sample<TypeParam>());
  const std::size_t size = bytes.size();
  bytes.push_back(0);
  const std::optional<WireError> error = Decode<TypeParam>(bytes);
  ASSERT_TRUE(error);
  EXPECT_EQ(error->fault, WireFault::kTrailingBytes);
  EXPECT_EQ(error->offset, size);
  EXPECT_EQ(error->left, 1u);
}

// The fuzz target's finding (session 16, fuzz/corpus/ros_wire/youbot_position_13gb): a youBot
// JointState whose `position` length prefix reads 0x66656c07 in a 265-byte body. roscpp resized
// the vector to 1.7 billion doubles (13,743,382,584 bytes) before checking; here it is an error
// before any allocation.
TEST(Wire, FuzzFindingOf266BytesIsALengthErrorNotAnAllocation) {
  const std::filesystem::path seed = std::filesystem::path(CONCHRC_TEST_DATA_DIR) / ".." / ".." /
                                     "fuzz" / "corpus" / "ros_wire" / "youbot_position_13gb";
  std::ifstream file(seed, std::ios::binary);
  ASSERT_TRUE(file) << seed;
  const Bytes input((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  ASSERT_EQ(input.size(), 266u);
  const Bytes body(input.begin() + 1, input.end());  // byte 0: the fuzz target's topic
  JointStateMsg message;
  const std::optional<WireError> error = Decode(body, &message);
  ASSERT_TRUE(error);
  EXPECT_EQ(error->fault, WireFault::kLengthTooLarge);
  EXPECT_EQ(error->type, "sensor_msgs/JointState");
  EXPECT_EQ(error->field, "position");
  EXPECT_EQ(error->count, 0x66656c07u);
  EXPECT_EQ(error->needed, 13743382584u);
  EXPECT_LT(error->left, 265u);
  EXPECT_TRUE(message.position.empty());
  EXPECT_EQ(ToString(*error),
            "sensor_msgs/JointState: length beyond the frame: field position: length 1717922823 "
            "needs 13743382584 bytes at least, " +
                std::to_string(error->left) + " left after its prefix at byte " +
                std::to_string(error->offset) + " of 265");
}

// The largest prefix of every kind of list: strings, doubles, bytes, messages. The bytes needed
// are computed in 64 bits: 0x20000001 doubles are 2^32 + 8 bytes, which roscpp's 32-bit product
// took for 8.
TEST(Wire, HugeLengthPrefixesAreErrorsWithTheExactBytesNeeded) {
  Frame names;
  names.Header("base").U32(0xffffffffu);
  std::optional<WireError> error = Decode<JointStateMsg>(names.bytes);
  ASSERT_TRUE(error);
  EXPECT_EQ(error->fault, WireFault::kLengthTooLarge);
  EXPECT_EQ(error->field, "name");
  EXPECT_EQ(error->needed, 4u * 0xffffffffull);  // each string at least its 4-byte length
  EXPECT_EQ(error->left, 0u);

  Frame doubles;
  doubles.Header("").U32(0).U32(0x20000001u).F64(1.0);
  error = Decode<JointStateMsg>(doubles.bytes);
  ASSERT_TRUE(error);
  EXPECT_EQ(error->field, "position");
  EXPECT_EQ(error->needed, 0x100000008ull);
  EXPECT_EQ(error->left, 8u);

  Frame image;
  image.Header("cam").U32(1).U32(1).Str("mono8").U8(0).U32(1).U32(0xffffffffu).U8(7);
  error = Decode<ImageMsg>(image.bytes);
  ASSERT_TRUE(error);
  EXPECT_EQ(error->field, "data");
  EXPECT_EQ(error->needed, 0xffffffffull);
  EXPECT_EQ(error->left, 1u);

  Frame frame_id;
  frame_id.U32(0).U32(0).U32(0).U32(0xfffffff0u).Str("x");
  error = Decode<PoseStampedMsg>(frame_id.bytes);
  ASSERT_TRUE(error);
  EXPECT_EQ(error->field, "header.frame_id");
  EXPECT_EQ(error->offset, 12u);
}

// Arrays of messages: the count is checked against the elements' least size (a JointValue is at
// least 24 bytes: time, two string lengths, a double) before any element is made, and a bad
// string inside an element names the element.
TEST(Wire, NestedArrayBombsAreErrorsNamingTheElement) {
  Frame bomb;
  bomb.Str("").Str("").U32(0).U32(1000000);
  for (int i = 0; i < 10; ++i) bomb.U32(0);  // 40 bytes: room for 1 element, not 1,000,000
  JointVelocitiesMsg message;
  std::optional<WireError> error = Decode(bomb.bytes, &message);
  ASSERT_TRUE(error);
  EXPECT_EQ(error->fault, WireFault::kLengthTooLarge);
  EXPECT_EQ(error->field, "velocities");
  EXPECT_EQ(error->needed, 24000000u);
  EXPECT_EQ(error->left, 40u);
  EXPECT_TRUE(message.velocities.empty());

  Frame inner;
  inner.Str("").Str("").U32(0).U32(3);
  for (int i = 0; i < 2; ++i) inner.U32(0).U32(0).Str("arm_joint_1").Str("s^-1 rad").F64(0.5);
  inner.U32(0).U32(0).U32(0x7fffffffu).U32(0).U32(0).U32(0).U32(0);
  error = Decode<JointPositionsMsg>(inner.bytes);
  ASSERT_TRUE(error);
  EXPECT_EQ(error->fault, WireFault::kLengthTooLarge);
  EXPECT_EQ(error->field, "positions[2].joint_uri");
  EXPECT_EQ(error->type, "brics_actuator/JointPositions");

  // each element of a string list is checked too
  Frame name;
  name.Header("").U32(2).Str("a").U32(100).Str("b");
  error = Decode<JointStateMsg>(name.bytes);
  ASSERT_TRUE(error);
  EXPECT_EQ(error->field, "name[1]");
}

// What the wire carries that the plain messages do not keep is read past: a header's sequence
// number, the odometry's covariances. A bool is any non-zero byte.
TEST(Wire, FieldsNotKeptAreReadPast) {
  Frame odometry;
  odometry.U32(41).U32(8).U32(0).Str("odom").Str("base_footprint");
  for (int i = 0; i < 7; ++i) odometry.F64(i);  // pose: position, orientation (x, y, z, w)
  for (int i = 0; i < 36; ++i) odometry.F64(1e3 + i);
  for (int i = 0; i < 6; ++i) odometry.F64(-i);
  for (int i = 0; i < 36; ++i) odometry.F64(2e3 + i);
  OdometryMsg message;
  const std::optional<WireError> error = Decode(odometry.bytes, &message);
  ASSERT_FALSE(error) << ToString(*error);
  EXPECT_DOUBLE_EQ(message.header.stamp, 8.0);
  EXPECT_EQ(message.child_frame_id, "base_footprint");
  EXPECT_EQ(message.pose.position, (std::array<double, 3>{0, 1, 2}));
  EXPECT_EQ(message.pose.orientation, (std::array<double, 4>{6, 3, 4, 5}));  // (w, x, y, z)
  EXPECT_EQ(message.twist.angular, (std::array<double, 3>{-3, -4, -5}));

  BoolMsg flag;
  ASSERT_FALSE(Decode(Frame().U8(2).bytes, &flag));
  EXPECT_TRUE(flag.data);
}

// Times as ros::Time(double) sends them: unset for 0 or less and NaN, the largest ROS time for
// anything beyond it (roscpp throws there).
TEST(Wire, TimesOutOfRosRangeAreEncodedWithoutThrowing) {
  const auto time_of = [](double t) {
    const Bytes bytes = Encoded(ClockMsg{t});
    std::uint32_t parts[2];
    std::memcpy(parts, bytes.data(), sizeof parts);
    return std::vector<std::uint32_t>{parts[0], parts[1]};
  };
  EXPECT_EQ(time_of(-1.0), (std::vector<std::uint32_t>{0, 0}));
  EXPECT_EQ(time_of(std::nan("")), (std::vector<std::uint32_t>{0, 0}));
  EXPECT_EQ(time_of(1e300), (std::vector<std::uint32_t>{4294967295u, 999999999u}));
  EXPECT_EQ(time_of(12.5), (std::vector<std::uint32_t>{12, 500000000}));
  EXPECT_EQ(time_of(1.9999999999), (std::vector<std::uint32_t>{2, 0}));  // rounding carries
}

}  // namespace
}  // namespace conchrc::bridge
