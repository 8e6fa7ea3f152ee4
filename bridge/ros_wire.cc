#include "bridge/ros_wire.h"

#include <bit>
#include <cmath>
#include <concepts>
#include <cstring>
#include <limits>
#include <type_traits>

namespace conchrc::bridge {
namespace {

static_assert(std::endian::native == std::endian::little,
              "the ROS 1 wire format is little-endian; this decoder copies numbers as they are");

// The field lists: each message's wire fields in its .msg order, written once as
// Fields(visitor, message) and walked by the decoder, the encoder and the least-size count
// alike. M is the message with its constness (const when encoding).
#define CONCHRC_WIRE_FIELDS(Type)                     \
  template <typename V, typename M>                   \
  requires std::same_as<std::remove_const_t<M>, Type> \
  void Fields(V& v, M& m)

// geometry_msgs/Vector3 and Point (x, y, z); Quaternion (x, y, z, w) into the plain (w, x, y, z).
using Xyz = std::array<double, 3>;
using Wxyz = std::array<double, 4>;
CONCHRC_WIRE_FIELDS(Xyz) {
  v.template Number<double>("x", m[0]);
  v.template Number<double>("y", m[1]);
  v.template Number<double>("z", m[2]);
}
CONCHRC_WIRE_FIELDS(Wxyz) {
  v.template Number<double>("x", m[1]);
  v.template Number<double>("y", m[2]);
  v.template Number<double>("z", m[3]);
  v.template Number<double>("w", m[0]);
}
CONCHRC_WIRE_FIELDS(Header) {
  v.Skip("seq", 4);
  v.Time("stamp", m.stamp);
  v.String("frame_id", m.frame_id);
}
CONCHRC_WIRE_FIELDS(ClockMsg) { v.Time("clock", m.clock); }
CONCHRC_WIRE_FIELDS(BoolMsg) { v.template Number<std::uint8_t>("data", m.data); }
CONCHRC_WIRE_FIELDS(StringMsg) { v.String("data", m.data); }
CONCHRC_WIRE_FIELDS(JointStateMsg) {
  v.Message("header", m.header);
  v.Array("name", m.name);
  v.Array("position", m.position);
  v.Array("velocity", m.velocity);
  v.Array("effort", m.effort);
}
CONCHRC_WIRE_FIELDS(JointCommandMsg) {
  v.template Number<std::int32_t>("mode", m.mode);
  v.Array("command", m.command);
  v.Array("names", m.names);
}
CONCHRC_WIRE_FIELDS(EndEffectorCommandMsg) {
  v.template Number<std::uint32_t>("id", m.id);
  v.String("command", m.command);
  v.String("args", m.args);
  v.String("sender", m.sender);
  v.template Number<std::uint32_t>("sequence", m.sequence);
}
CONCHRC_WIRE_FIELDS(AssemblyStateMsg) {
  v.template Number<std::uint8_t>("ready", m.ready);
  v.template Number<std::uint8_t>("enabled", m.enabled);
  v.template Number<std::uint8_t>("stopped", m.stopped);
  v.template Number<std::uint8_t>("error", m.error);
  v.template Number<std::uint8_t>("estop_button", m.estop_button);
  v.template Number<std::uint8_t>("estop_source", m.estop_source);
}
CONCHRC_WIRE_FIELDS(EndEffectorStateMsg) {
  v.Time("timestamp", m.timestamp);
  v.template Number<std::uint32_t>("id", m.id);
  v.template Number<std::uint8_t>("enabled", m.enabled);
  v.template Number<std::uint8_t>("calibrated", m.calibrated);
  v.template Number<std::uint8_t>("ready", m.ready);
  v.template Number<std::uint8_t>("moving", m.moving);
  v.template Number<std::uint8_t>("gripping", m.gripping);
  v.template Number<std::uint8_t>("missed", m.missed);
  v.template Number<std::uint8_t>("error", m.error);
  v.template Number<std::uint8_t>("reverse", m.reverse);
  v.template Number<float>("position", m.position);
  v.template Number<float>("force", m.force);
  v.String("state", m.state);
  v.String("command", m.command);
  v.String("command_sender", m.command_sender);
  v.template Number<std::uint32_t>("command_sequence", m.command_sequence);
}
CONCHRC_WIRE_FIELDS(HeadPanCommandMsg) {
  v.template Number<float>("target", m.target);
  v.template Number<float>("speed_ratio", m.speed_ratio);
  v.template Number<std::uint8_t>("enable_pan_request", m.enable_pan_request);
}
CONCHRC_WIRE_FIELDS(TwistMsg) {
  v.Message("linear", m.linear);
  v.Message("angular", m.angular);
}
CONCHRC_WIRE_FIELDS(PoseMsg) {
  v.Message("position", m.position);
  v.Message("orientation", m.orientation);
}
// PoseWithCovariance and TwistWithCovariance: the covariances are not kept
CONCHRC_WIRE_FIELDS(OdometryMsg) {
  v.Message("header", m.header);
  v.String("child_frame_id", m.child_frame_id);
  v.Message("pose.pose", m.pose);
  v.Skip("pose.covariance", 36 * 8);
  v.Message("twist.twist", m.twist);
  v.Skip("twist.covariance", 36 * 8);
}
CONCHRC_WIRE_FIELDS(PoseStampedMsg) {
  v.Message("header", m.header);
  v.Message("pose", m.pose);
}
CONCHRC_WIRE_FIELDS(ImuMsg) {
  v.Message("header", m.header);
  v.Message("orientation", m.orientation);
  v.Fixed("orientation_covariance", m.orientation_covariance);
  v.Message("angular_velocity", m.angular_velocity);
  v.Fixed("angular_velocity_covariance", m.angular_velocity_covariance);
  v.Message("linear_acceleration", m.linear_acceleration);
  v.Fixed("linear_acceleration_covariance", m.linear_acceleration_covariance);
}
CONCHRC_WIRE_FIELDS(ImageMsg) {
  v.Message("header", m.header);
  v.template Number<std::uint32_t>("height", m.height);
  v.template Number<std::uint32_t>("width", m.width);
  v.String("encoding", m.encoding);
  v.template Number<std::uint8_t>("is_bigendian", m.is_bigendian);
  v.template Number<std::uint32_t>("step", m.step);
  v.Array("data", m.data);
}
CONCHRC_WIRE_FIELDS(PoisonMsg) {
  v.String("originator", m.originator);
  v.String("description", m.description);
  v.template Number<float>("qos", m.qos);
}
CONCHRC_WIRE_FIELDS(JointValueMsg) {
  v.Time("timeStamp", m.time_stamp);
  v.String("joint_uri", m.joint_uri);
  v.String("unit", m.unit);
  v.template Number<double>("value", m.value);
}
CONCHRC_WIRE_FIELDS(JointPositionsMsg) {
  v.Message("poisonStamp", m.poison_stamp);
  v.Array("positions", m.positions);
}
CONCHRC_WIRE_FIELDS(JointVelocitiesMsg) {
  v.Message("poisonStamp", m.poison_stamp);
  v.Array("velocities", m.velocities);
}
#undef CONCHRC_WIRE_FIELDS

constexpr std::size_t kLengthSize = 4;  // the uint32 count of a string or an array
constexpr std::size_t kTimeSize = 8;    // uint32 sec, uint32 nsec

// The least number of bytes a value of type T takes on the wire: a string or an array is at
// least its count; a message the sum of its fields'.
class LeastSize {
 public:
  template <typename Wire, typename Plain>
  void Number(const char* /*name*/, const Plain& /*value*/) {
    bytes += sizeof(Wire);
  }
  void Time(const char* /*name*/, const double& /*value*/) { bytes += kTimeSize; }
  void String(const char* /*name*/, const std::string& /*value*/) { bytes += kLengthSize; }
  void Skip(const char* /*name*/, std::size_t size) { bytes += size; }
  template <std::size_t N>
  void Fixed(const char* /*name*/, const std::array<double, N>& /*values*/) {
    bytes += N * sizeof(double);
  }
  template <typename T>
  void Array(const char* /*name*/, const std::vector<T>& /*values*/) {
    bytes += kLengthSize;
  }
  template <typename M>
  void Message(const char* /*name*/, const M& message) {
    Fields(*this, message);
  }
  std::size_t bytes = 0;
};

template <typename T>
std::size_t LeastWireSize() {
  if constexpr (std::is_arithmetic_v<T>) {
    return sizeof(T);
  } else if constexpr (std::is_same_v<T, std::string>) {
    return kLengthSize;
  } else {
    static const std::size_t bytes = [] {
      const T prototype{};
      LeastSize count;
      Fields(count, prototype);
      return count.bytes;
    }();
    return bytes;
  }
}

// Reads the fields in order, each one only after checking that its bytes are there. After the
// first error every read does nothing (the fields keep their defaults).
class Decoder {
 public:
  Decoder(const std::uint8_t* bytes, std::size_t size) : bytes_(bytes), size_(size) {}

  template <typename Wire, typename Plain>
  void Number(const char* name, Plain& value) {
    Wire wire{};
    if (Read(name, &wire, sizeof wire)) value = static_cast<Plain>(wire);
  }
  void Time(const char* name, double& value) {
    std::uint32_t parts[2] = {0, 0};
    if (Read(name, parts, sizeof parts)) {
      value = static_cast<double>(parts[0]) + 1e-9 * static_cast<double>(parts[1]);
    }
  }
  void String(const char* name, std::string& value) {
    const std::size_t length = Length(name, 1);
    if (failed()) return;
    value.assign(reinterpret_cast<const char*>(bytes_ + at_), length);
    at_ += length;
  }
  void Skip(const char* name, std::size_t size) { Read(name, nullptr, size); }
  template <std::size_t N>
  void Fixed(const char* name, std::array<double, N>& values) {
    Read(name, values.data(), N * sizeof(double));
  }
  template <typename T>
  void Array(const char* name, std::vector<T>& values) {
    const std::size_t count = Length(name, LeastWireSize<T>());
    if (failed()) return;
    values.clear();
    if constexpr (std::is_arithmetic_v<T>) {
      values.resize(count);
      if (count > 0) Read(name, values.data(), count * sizeof(T));
    } else {
      values.resize(count);  // bounded: count * (least size) <= the bytes left
      for (std::size_t i = 0; i < count && !failed(); ++i) {
        path_.push_back({name, static_cast<std::int64_t>(i)});
        if constexpr (std::is_same_v<T, std::string>) {
          String(nullptr, values[i]);
        } else {
          Fields(*this, values[i]);
        }
        path_.pop_back();
      }
    }
  }
  template <typename M>
  void Message(const char* name, M& message) {
    path_.push_back({name, -1});
    Fields(*this, message);
    path_.pop_back();
  }

  bool failed() const { return error_.has_value(); }
  // The error, or a trailing-bytes one when the message ended before the frame did.
  std::optional<WireError> Finish() {
    if (!failed() && at_ != size_) {
      error_ = Error(WireFault::kTrailingBytes, nullptr, at_, 0, 0, size_ - at_);
    }
    return std::move(error_);
  }

 private:
  struct Step {
    const char* name;    // nullptr: an array's element itself
    std::int64_t index;  // >= 0: element `index` of the array `name`
  };

  std::size_t left() const { return size_ - at_; }

  // Copies `size` bytes of the field into `out` (nullptr: skips them), or fails.
  bool Read(const char* name, void* out, std::size_t size) {
    if (failed()) return false;
    if (size > left()) {
      error_ = Error(WireFault::kTruncated, name, at_, 0, size, left());
      return false;
    }
    if (out != nullptr && size > 0) std::memcpy(out, bytes_ + at_, size);
    at_ += size;
    return true;
  }
  // A count whose elements take at least `least` bytes each, checked against the bytes left.
  std::size_t Length(const char* name, std::size_t least) {
    const std::size_t at = at_;
    std::uint32_t count = 0;
    if (!Read(name, &count, sizeof count)) return 0;
    // both factors below 2^32: the product fits in 64 bits
    const std::uint64_t needed = std::uint64_t{count} * std::uint64_t{least};
    if (needed > left()) {
      error_ = Error(WireFault::kLengthTooLarge, name, at, count, needed, left());
      return 0;
    }
    return count;
  }
  WireError Error(WireFault fault, const char* name, std::size_t offset, std::uint64_t count,
                  std::uint64_t needed, std::size_t left) const {
    WireError error;
    error.fault = fault;
    for (const Step& step : path_) {
      if (step.name != nullptr) {
        if (!error.field.empty()) error.field += '.';
        error.field += step.name;
      }
      if (step.index >= 0) error.field += '[' + std::to_string(step.index) + ']';
    }
    if (name != nullptr) {
      if (!error.field.empty()) error.field += '.';
      error.field += name;
    }
    error.offset = offset;
    error.count = count;
    error.needed = needed;
    error.left = left;
    error.size = size_;
    return error;
  }

  const std::uint8_t* bytes_;
  std::size_t size_;
  std::size_t at_ = 0;
  std::vector<Step> path_;
  std::optional<WireError> error_;
};

// ros::Time(double)'s seconds and nanoseconds, without its exception: 0 for unset (0 or less,
// NaN), the largest ROS time beyond it.
void EncodeTime(double t, std::uint32_t parts[2]) {
  constexpr std::uint32_t kMax = std::numeric_limits<std::uint32_t>::max();
  if (!(t > 0.0)) {
    parts[0] = parts[1] = 0;
  } else if (t >= static_cast<double>(kMax)) {
    parts[0] = kMax;
    parts[1] = 999999999;
  } else {
    std::uint32_t sec = static_cast<std::uint32_t>(std::floor(t));
    std::uint32_t nsec = static_cast<std::uint32_t>(std::round((t - sec) * 1e9));
    sec += nsec / 1000000000u;
    nsec %= 1000000000u;
    parts[0] = sec;
    parts[1] = nsec;
  }
}

class Encoder {
 public:
  explicit Encoder(std::vector<std::uint8_t>* bytes) : bytes_(bytes) { bytes_->clear(); }

  template <typename Wire, typename Plain>
  void Number(const char* /*name*/, const Plain& value) {
    const Wire wire = static_cast<Wire>(value);
    Append(&wire, sizeof wire);
  }
  void Time(const char* /*name*/, const double& value) {
    std::uint32_t parts[2];
    EncodeTime(value, parts);
    Append(parts, sizeof parts);
  }
  void String(const char* /*name*/, const std::string& value) {
    AppendLength(value.size());
    Append(value.data(), value.size());
  }
  void Skip(const char* /*name*/, std::size_t size) { bytes_->resize(bytes_->size() + size, 0); }
  template <std::size_t N>
  void Fixed(const char* /*name*/, const std::array<double, N>& values) {
    Append(values.data(), N * sizeof(double));
  }
  template <typename T>
  void Array(const char* name, const std::vector<T>& values) {
    AppendLength(values.size());
    if constexpr (std::is_arithmetic_v<T>) {
      Append(values.data(), values.size() * sizeof(T));
    } else {
      for (const T& value : values) {
        if constexpr (std::is_same_v<T, std::string>) {
          String(name, value);
        } else {
          Fields(*this, value);
        }
      }
    }
  }
  template <typename M>
  void Message(const char* /*name*/, const M& message) {
    Fields(*this, message);
  }

 private:
  void Append(const void* data, std::size_t size) {
    const auto* first = static_cast<const std::uint8_t*>(data);
    bytes_->insert(bytes_->end(), first, first + size);
  }
  void AppendLength(std::size_t length) {
    const auto count = static_cast<std::uint32_t>(length);
    Append(&count, sizeof count);
  }
  std::vector<std::uint8_t>* bytes_;
};

const char* ToString(WireFault fault) {
  switch (fault) {
    case WireFault::kTruncated:
      return "truncated";
    case WireFault::kLengthTooLarge:
      return "length beyond the frame";
    case WireFault::kTrailingBytes:
      return "trailing bytes";
  }
  return "?";
}

}  // namespace

std::string ToString(const WireError& e) {
  std::string text = e.type.empty() ? std::string("message") : e.type;
  if (!e.topic.empty()) text += " on " + e.topic;
  text += ": ";
  text += ToString(e.fault);
  const std::string of = " of " + std::to_string(e.size);
  switch (e.fault) {
    case WireFault::kTruncated:
      text += ": field " + e.field + " needs " + std::to_string(e.needed) + " bytes at byte " +
              std::to_string(e.offset) + of + ", " + std::to_string(e.left) + " left";
      break;
    case WireFault::kLengthTooLarge:
      text += ": field " + e.field + ": length " + std::to_string(e.count) + " needs " +
              std::to_string(e.needed) + " bytes at least, " + std::to_string(e.left) +
              " left after its prefix at byte " + std::to_string(e.offset) + of;
      break;
    case WireFault::kTrailingBytes:
      text += ": " + std::to_string(e.left) + " bytes after the message's end at byte " +
              std::to_string(e.offset) + of;
      break;
  }
  return text;
}

template <typename Message>
std::optional<WireError> DecodeWire(const std::uint8_t* bytes, std::size_t size, Message* message) {
  *message = Message();
  Decoder decoder(bytes, size);
  Fields(decoder, *message);
  std::optional<WireError> error = decoder.Finish();
  if (error) error->type = WireDataType<Message>();
  return error;
}

template <typename Message>
void EncodeWire(const Message& message, std::vector<std::uint8_t>* bytes) {
  Encoder encoder(bytes);
  Fields(encoder, message);
}

// Every message of ros_messages.h with its ROS data type.
#define CONCHRC_WIRE_MESSAGE(Plain, DataType)                                                    \
  template <>                                                                                    \
  const char* WireDataType<Plain>() {                                                            \
    return DataType;                                                                             \
  }                                                                                              \
  template std::optional<WireError> DecodeWire<Plain>(const std::uint8_t*, std::size_t, Plain*); \
  template void EncodeWire<Plain>(const Plain&, std::vector<std::uint8_t>*);
CONCHRC_WIRE_MESSAGE(ClockMsg, "rosgraph_msgs/Clock")
CONCHRC_WIRE_MESSAGE(BoolMsg, "std_msgs/Bool")
CONCHRC_WIRE_MESSAGE(StringMsg, "std_msgs/String")
CONCHRC_WIRE_MESSAGE(JointStateMsg, "sensor_msgs/JointState")
CONCHRC_WIRE_MESSAGE(JointCommandMsg, "baxter_core_msgs/JointCommand")
CONCHRC_WIRE_MESSAGE(EndEffectorCommandMsg, "baxter_core_msgs/EndEffectorCommand")
CONCHRC_WIRE_MESSAGE(EndEffectorStateMsg, "baxter_core_msgs/EndEffectorState")
CONCHRC_WIRE_MESSAGE(HeadPanCommandMsg, "baxter_core_msgs/HeadPanCommand")
CONCHRC_WIRE_MESSAGE(AssemblyStateMsg, "baxter_core_msgs/AssemblyState")
CONCHRC_WIRE_MESSAGE(TwistMsg, "geometry_msgs/Twist")
CONCHRC_WIRE_MESSAGE(OdometryMsg, "nav_msgs/Odometry")
CONCHRC_WIRE_MESSAGE(PoseStampedMsg, "geometry_msgs/PoseStamped")
CONCHRC_WIRE_MESSAGE(ImuMsg, "sensor_msgs/Imu")
CONCHRC_WIRE_MESSAGE(ImageMsg, "sensor_msgs/Image")
CONCHRC_WIRE_MESSAGE(JointPositionsMsg, "brics_actuator/JointPositions")
CONCHRC_WIRE_MESSAGE(JointVelocitiesMsg, "brics_actuator/JointVelocities")
#undef CONCHRC_WIRE_MESSAGE

}  // namespace conchrc::bridge
