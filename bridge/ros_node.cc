// Compiled as C++17 (see ros_node.h): the only translation unit of the bridge library that
// includes roscpp and the message headers.
#include "bridge/ros_node.h"

#include <baxter_core_msgs/EndEffectorCommand.h>
#include <baxter_core_msgs/EndEffectorState.h>
#include <baxter_core_msgs/HeadPanCommand.h>
#include <baxter_core_msgs/JointCommand.h>
#include <brics_actuator/JointPositions.h>
#include <brics_actuator/JointVelocities.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Bool.h>
#include <std_msgs/String.h>

#include <array>
#include <atomic>
#include <boost/array.hpp>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <mutex>
#include <type_traits>
#include <vector>

namespace conchrc::bridge {
namespace {

// roscpp allows one node per process.
std::atomic<bool> g_node_alive{false};

// Each plain message, its ROS type (the table Publisher and Subscribe instantiate over).
template <typename Message>
struct RosType;

#define CONCHRC_ROS_TYPE(Plain, Ros) \
  template <>                        \
  struct RosType<Plain> {            \
    using type = Ros;                \
  };
CONCHRC_ROS_TYPE(ClockMsg, rosgraph_msgs::Clock)
CONCHRC_ROS_TYPE(BoolMsg, std_msgs::Bool)
CONCHRC_ROS_TYPE(StringMsg, std_msgs::String)
CONCHRC_ROS_TYPE(JointStateMsg, sensor_msgs::JointState)
CONCHRC_ROS_TYPE(JointCommandMsg, baxter_core_msgs::JointCommand)
CONCHRC_ROS_TYPE(EndEffectorCommandMsg, baxter_core_msgs::EndEffectorCommand)
CONCHRC_ROS_TYPE(EndEffectorStateMsg, baxter_core_msgs::EndEffectorState)
CONCHRC_ROS_TYPE(HeadPanCommandMsg, baxter_core_msgs::HeadPanCommand)
CONCHRC_ROS_TYPE(TwistMsg, geometry_msgs::Twist)
CONCHRC_ROS_TYPE(OdometryMsg, nav_msgs::Odometry)
CONCHRC_ROS_TYPE(PoseStampedMsg, geometry_msgs::PoseStamped)
CONCHRC_ROS_TYPE(ImuMsg, sensor_msgs::Imu)
CONCHRC_ROS_TYPE(ImageMsg, sensor_msgs::Image)
CONCHRC_ROS_TYPE(JointPositionsMsg, brics_actuator::JointPositions)
CONCHRC_ROS_TYPE(JointVelocitiesMsg, brics_actuator::JointVelocities)
#undef CONCHRC_ROS_TYPE

// The field lists. Each pair of a plain struct (ros_messages.h) and its ROS message is written
// once, as Fields(plain, ros, link): `link(plain.a, ros.b)` for every field the cell uses. The
// same list converts both ways: a Link<kToRos> copies each plain field onto the ROS one
// (Publish), a Link<kFromRos> each ROS field onto the plain one (Subscribe). Plain and Ros are
// deduced with their constness (const on the side read), so one body serves both.
#define CONCHRC_FIELDS(PlainType, RosType)                                  \
  template <typename Plain, typename Ros, typename Link>                    \
  std::enable_if_t<std::is_same_v<std::remove_const_t<Plain>, PlainType> && \
                   std::is_same_v<std::remove_const_t<Ros>, RosType>>       \
  Fields(Plain& plain, Ros& ros, const Link& link)

// Points and vectors as (x, y, z).
template <typename Plain, typename Ros, typename Link>
std::enable_if_t<std::is_same_v<std::remove_const_t<Plain>, std::array<double, 3>> &&
                 (std::is_same_v<std::remove_const_t<Ros>, geometry_msgs::Vector3> ||
                  std::is_same_v<std::remove_const_t<Ros>, geometry_msgs::Point>)>
Fields(Plain& plain, Ros& ros, const Link& link) {
  link(plain[0], ros.x);
  link(plain[1], ros.y);
  link(plain[2], ros.z);
}
// Quaternions: plain (w, x, y, z).
using Wxyz = std::array<double, 4>;
CONCHRC_FIELDS(Wxyz, geometry_msgs::Quaternion) {
  link(plain[0], ros.w);
  link(plain[1], ros.x);
  link(plain[2], ros.y);
  link(plain[3], ros.z);
}
CONCHRC_FIELDS(Header, std_msgs::Header) {
  link(plain.stamp, ros.stamp);
  link(plain.frame_id, ros.frame_id);
}
CONCHRC_FIELDS(ClockMsg, rosgraph_msgs::Clock) { link(plain.clock, ros.clock); }
CONCHRC_FIELDS(BoolMsg, std_msgs::Bool) { link(plain.data, ros.data); }
CONCHRC_FIELDS(StringMsg, std_msgs::String) { link(plain.data, ros.data); }
CONCHRC_FIELDS(JointStateMsg, sensor_msgs::JointState) {
  link(plain.header, ros.header);
  link(plain.name, ros.name);
  link(plain.position, ros.position);
  link(plain.velocity, ros.velocity);
  link(plain.effort, ros.effort);
}
CONCHRC_FIELDS(JointCommandMsg, baxter_core_msgs::JointCommand) {
  link(plain.mode, ros.mode);
  link(plain.command, ros.command);
  link(plain.names, ros.names);
}
CONCHRC_FIELDS(EndEffectorCommandMsg, baxter_core_msgs::EndEffectorCommand) {
  link(plain.id, ros.id);
  link(plain.command, ros.command);
  link(plain.args, ros.args);
  link(plain.sender, ros.sender);
  link(plain.sequence, ros.sequence);
}
CONCHRC_FIELDS(EndEffectorStateMsg, baxter_core_msgs::EndEffectorState) {
  link(plain.timestamp, ros.timestamp);
  link(plain.id, ros.id);
  link(plain.enabled, ros.enabled);
  link(plain.calibrated, ros.calibrated);
  link(plain.ready, ros.ready);
  link(plain.moving, ros.moving);
  link(plain.gripping, ros.gripping);
  link(plain.missed, ros.missed);
  link(plain.error, ros.error);
  link(plain.reverse, ros.reverse);
  link(plain.position, ros.position);
  link(plain.force, ros.force);
  link(plain.state, ros.state);
  link(plain.command, ros.command);
  link(plain.command_sender, ros.command_sender);
  link(plain.command_sequence, ros.command_sequence);
}
CONCHRC_FIELDS(HeadPanCommandMsg, baxter_core_msgs::HeadPanCommand) {
  link(plain.target, ros.target);
  link(plain.speed_ratio, ros.speed_ratio);
  link(plain.enable_pan_request, ros.enable_pan_request);
}
CONCHRC_FIELDS(TwistMsg, geometry_msgs::Twist) {
  link(plain.linear, ros.linear);
  link(plain.angular, ros.angular);
}
CONCHRC_FIELDS(PoseMsg, geometry_msgs::Pose) {
  link(plain.position, ros.position);
  link(plain.orientation, ros.orientation);
}
// the covariances stay zero
CONCHRC_FIELDS(OdometryMsg, nav_msgs::Odometry) {
  link(plain.header, ros.header);
  link(plain.child_frame_id, ros.child_frame_id);
  link(plain.pose, ros.pose.pose);
  link(plain.twist, ros.twist.twist);
}
CONCHRC_FIELDS(PoseStampedMsg, geometry_msgs::PoseStamped) {
  link(plain.header, ros.header);
  link(plain.pose, ros.pose);
}
CONCHRC_FIELDS(ImuMsg, sensor_msgs::Imu) {
  link(plain.header, ros.header);
  link(plain.orientation, ros.orientation);
  link(plain.orientation_covariance, ros.orientation_covariance);
  link(plain.angular_velocity, ros.angular_velocity);
  link(plain.angular_velocity_covariance, ros.angular_velocity_covariance);
  link(plain.linear_acceleration, ros.linear_acceleration);
  link(plain.linear_acceleration_covariance, ros.linear_acceleration_covariance);
}
CONCHRC_FIELDS(ImageMsg, sensor_msgs::Image) {
  link(plain.header, ros.header);
  link(plain.height, ros.height);
  link(plain.width, ros.width);
  link(plain.encoding, ros.encoding);
  link(plain.is_bigendian, ros.is_bigendian);
  link(plain.step, ros.step);
  link(plain.data, ros.data);
}
CONCHRC_FIELDS(PoisonMsg, brics_actuator::Poison) {
  link(plain.originator, ros.originator);
  link(plain.description, ros.description);
  link(plain.qos, ros.qos);
}
CONCHRC_FIELDS(JointValueMsg, brics_actuator::JointValue) {
  link(plain.time_stamp, ros.timeStamp);
  link(plain.joint_uri, ros.joint_uri);
  link(plain.unit, ros.unit);
  link(plain.value, ros.value);
}
CONCHRC_FIELDS(JointPositionsMsg, brics_actuator::JointPositions) {
  link(plain.poison_stamp, ros.poisonStamp);
  link(plain.positions, ros.positions);
}
CONCHRC_FIELDS(JointVelocitiesMsg, brics_actuator::JointVelocities) {
  link(plain.poison_stamp, ros.poisonStamp);
  link(plain.velocities, ros.velocities);
}
#undef CONCHRC_FIELDS

template <typename T>
struct IsSequence : std::false_type {};  // a variable-length list: resized to the source's
template <typename T, typename A>
struct IsSequence<std::vector<T, A>> : std::true_type {};
template <typename T>
struct IsFixedArray : std::false_type {};  // a fixed-size array of numbers (covariances)
template <std::size_t N>
struct IsFixedArray<std::array<double, N>> : std::true_type {};
template <std::size_t N>
struct IsFixedArray<boost::array<double, N>> : std::true_type {};

enum class Direction { kToRos, kFromRos };

// One field copied in direction D. Leaves: a value of the same type, or a number of another
// arithmetic type, assigned (as the fields' own assignment converts); times as seconds
// (ros::Time refuses negative times, so unset, 0 or below, stays zero); lists element by element;
// anything else is a nested message with a field list of its own.
template <Direction D>
struct Link {
  template <typename Plain, typename Ros>
  void operator()(Plain& plain, Ros& ros) const {
    using P = std::remove_const_t<Plain>;
    using R = std::remove_const_t<Ros>;
    if constexpr (std::is_same_v<P, R> || (std::is_arithmetic_v<P> && std::is_arithmetic_v<R>)) {
      if constexpr (D == Direction::kToRos) {
        ros = plain;
      } else {
        plain = ros;
      }
    } else if constexpr (std::is_same_v<P, double> && std::is_same_v<R, ros::Time>) {
      if constexpr (D == Direction::kToRos) {
        ros = plain > 0.0 ? ros::Time(plain) : ros::Time();
      } else {
        plain = ros.toSec();
      }
    } else if constexpr (IsSequence<P>::value && IsSequence<R>::value) {
      if constexpr (D == Direction::kToRos) {
        ros.resize(plain.size());
      } else {
        plain.resize(ros.size());
      }
      for (std::size_t i = 0; i < plain.size(); ++i) (*this)(plain[i], ros[i]);
    } else if constexpr (IsFixedArray<P>::value && IsFixedArray<R>::value) {
      static_assert(std::tuple_size<P>::value == R::static_size, "arrays of different sizes");
      for (std::size_t i = 0; i < plain.size(); ++i) (*this)(plain[i], ros[i]);
    } else {
      Fields(plain, ros, *this);
    }
  }
};

// The two directions of every message's one field list.
template <typename Message>
void ToRos(const Message& plain, typename RosType<Message>::type* ros) {
  Link<Direction::kToRos>()(plain, *ros);
}
template <typename Message>
void FromRos(const typename RosType<Message>::type& ros, Message* plain) {
  Link<Direction::kFromRos>()(*plain, ros);
}

// The node's bag, shared by its publishers and subscriptions (publishing is thread-safe).
class BagRecorder {
 public:
  void Open(const std::string& path) {
    std::lock_guard<std::mutex> lock(mutex_);
    bag_ = std::make_unique<BagWriter>(path);
    connections_.clear();
    failure_.clear();
  }
  template <typename Ros>
  void Record(const std::string& topic, const Ros& message) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!bag_) return;
    // the connection (with its message definition, a few KB for an Image) is made once per
    // topic: a node publishes or subscribes to a topic with one type
    auto found = connections_.find(topic);
    if (found == connections_.end()) {
      found = connections_
                  .emplace(topic, bag_->Connect({topic, ros::message_traits::DataType<Ros>::value(),
                                                 ros::message_traits::MD5Sum<Ros>::value(),
                                                 ros::message_traits::Definition<Ros>::value()}))
                  .first;
    }
    const std::uint32_t connection = found->second;
    const std::uint32_t length = ros::serialization::serializationLength(message);
    buffer_.resize(length);
    ros::serialization::OStream stream(buffer_.data(), length);
    ros::serialization::serialize(stream, message);
    const ros::WallTime now = ros::WallTime::now();
    try {
      bag_->Write(connection, {now.sec, now.nsec}, buffer_.data(), length);
    } catch (const BagError& error) {
      // a full disk must not stop the robots: the recording ends, FinishBag says why
      failure_ = error.what();
      bag_.reset();  // removes the partial file
    }
  }
  std::uint64_t Finish() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!failure_.empty()) {
      const std::string failure = failure_;
      failure_.clear();
      throw BagError(failure);
    }
    if (!bag_) return 0;
    const std::unique_ptr<BagWriter> bag = std::move(bag_);
    bag->Close();
    return bag->messages();
  }

 private:
  std::mutex mutex_;
  std::unique_ptr<BagWriter> bag_;
  std::map<std::string, std::uint32_t> connections_;  // topic -> the bag's connection id
  std::string failure_;
  std::vector<std::uint8_t> buffer_;
};

}  // namespace

template <typename Message>
struct Publisher<Message>::Impl {
  ros::Publisher publisher;
  std::string topic;
  std::shared_ptr<BagRecorder> recorder;
};

template <typename Message>
void Publisher<Message>::Publish(const Message& message) const {
  if (!impl_) return;
  typename RosType<Message>::type out;
  ToRos(message, &out);
  impl_->publisher.publish(out);
  impl_->recorder->Record(impl_->topic, out);
}

template <typename Message>
int Publisher<Message>::subscribers() const {
  return impl_ ? static_cast<int>(impl_->publisher.getNumSubscribers()) : 0;
}

template <typename Message>
const std::string& Publisher<Message>::topic() const {
  static const std::string kNone;
  return impl_ ? impl_->topic : kNone;
}

struct Subscription::Impl {
  ros::Subscriber subscriber;
};

int Subscription::publishers() const {
  return impl_ ? static_cast<int>(impl_->subscriber.getNumPublishers()) : 0;
}

struct RosNode::Impl {
  ros::CallbackQueue queue;
  std::unique_ptr<ros::NodeHandle> handle;
  std::shared_ptr<BagRecorder> recorder = std::make_shared<BagRecorder>();
  Subscription clock_recording;  // roscpp reads /clock itself: the bag's own subscription
};

RosNode::RosNode(const std::string& name, const std::string& master_uri, double wait_for_master)
    : impl_(std::make_unique<Impl>()) {
  if (g_node_alive.exchange(true)) {
    std::fprintf(stderr, "conchrc: a second RosNode in one process (roscpp allows one)\n");
    std::abort();
  }
  std::map<std::string, std::string> remappings;
  if (!master_uri.empty()) remappings["__master"] = master_uri;
  try {
    ros::init(remappings, name, ros::init_options::NoSigintHandler);
  } catch (const ros::Exception& error) {
    g_node_alive = false;
    throw RosError(std::string("cannot start ROS node '") + name + "': " + error.what());
  }
  // a node handle would block (retrying forever) without a master: wait for it first
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(wait_for_master);
  while (!ros::master::check()) {
    if (ros::WallTime::now() >= deadline) {
      g_node_alive = false;
      throw RosError("no ROS master at " + ros::master::getURI() + " (ROS_MASTER_URI)");
    }
    ros::WallDuration(0.05).sleep();
  }
  // a master lost later must not hang the node's calls forever
  ros::master::setRetryTimeout(ros::WallDuration(1.0));
  impl_->handle = std::make_unique<ros::NodeHandle>();
}

RosNode::~RosNode() {
  impl_->handle.reset();
  ros::shutdown();
  g_node_alive = false;
}

template <typename Message>
Publisher<Message> RosNode::Advertise(const std::string& topic, int queue_size, bool latch) {
  Publisher<Message> publisher;
  publisher.impl_ = std::make_shared<typename Publisher<Message>::Impl>();
  publisher.impl_->publisher = impl_->handle->advertise<typename RosType<Message>::type>(
      topic, static_cast<uint32_t>(queue_size), latch);
  publisher.impl_->topic = impl_->handle->resolveName(topic);
  publisher.impl_->recorder = impl_->recorder;
  return publisher;
}

template <typename Message>
Subscription RosNode::Subscribe(const std::string& topic, int queue_size,
                                std::function<void(const Message&)> callback) {
  using Ros = typename RosType<Message>::type;
  ros::SubscribeOptions options;
  options.template init<Ros>(
      topic, static_cast<uint32_t>(queue_size),
      [callback, recorder = impl_->recorder,
       resolved = impl_->handle->resolveName(topic)](const boost::shared_ptr<const Ros>& in) {
        recorder->Record(resolved, *in);
        Message message;
        FromRos(*in, &message);
        callback(message);
      });
  options.callback_queue = &impl_->queue;
  options.transport_hints = ros::TransportHints().tcpNoDelay();
  Subscription subscription;
  subscription.impl_ = std::make_shared<Subscription::Impl>();
  subscription.impl_->subscriber = impl_->handle->subscribe(options);
  return subscription;
}

void RosNode::Spin() { impl_->queue.callAvailable(ros::WallDuration(0)); }

void RosNode::SpinFor(double seconds) {
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(seconds);
  while (ros::ok() && ros::WallTime::now() < deadline) {
    impl_->queue.callAvailable(ros::WallDuration(0.005));
  }
}

double RosNode::Now() const { return ros::Time::now().toSec(); }
bool RosNode::SimTime() const { return ros::Time::isSimTime(); }

bool RosNode::ok() const { return ros::ok(); }
bool RosNode::MasterReachable() const { return ros::master::check(); }

void RosNode::SetParam(const std::string& key, bool value) { ros::param::set(key, value); }
void RosNode::SetParam(const std::string& key, double value) { ros::param::set(key, value); }
bool RosNode::GetParam(const std::string& key, bool* value) const {
  return ros::param::get(key, *value);
}

std::string RosNode::Resolve(const std::string& topic) const {
  return impl_->handle->resolveName(topic);
}

void RosNode::RecordBag(const std::string& path) {
  impl_->recorder->Open(path);
  // the simulated clock is read by roscpp, not through a subscription of ours
  if (SimTime()) {
    impl_->clock_recording = Subscribe<ClockMsg>("/clock", 100, [](const ClockMsg&) {});
  }
}

std::uint64_t RosNode::FinishBag() {
  impl_->clock_recording.Reset();
  return impl_->recorder->Finish();
}

template <typename Message>
bool DecodeRosMessage(const std::uint8_t* bytes, std::size_t size, Message* message) {
  using Ros = typename RosType<Message>::type;
  // as roscpp's SubscriptionCallbackHelperT::deserialize, inside MessageDeserializer's catch
  Ros in;
  try {
    ros::serialization::IStream stream(const_cast<std::uint8_t*>(bytes),
                                       static_cast<std::uint32_t>(size));
    ros::serialization::deserialize(stream, in);
  } catch (const std::exception&) {
    return false;
  }
  *message = Message();
  FromRos(in, message);
  return true;
}

// The message types of ros_messages.h, instantiated here (the only place that knows ROS).
#define CONCHRC_ROS_MESSAGE(Plain)                                                    \
  template class Publisher<Plain>;                                                    \
  template Publisher<Plain> RosNode::Advertise<Plain>(const std::string&, int, bool); \
  template Subscription RosNode::Subscribe<Plain>(const std::string&, int,            \
                                                  std::function<void(const Plain&)>); \
  template bool DecodeRosMessage<Plain>(const std::uint8_t*, std::size_t, Plain*);
CONCHRC_ROS_MESSAGE(ClockMsg)
CONCHRC_ROS_MESSAGE(BoolMsg)
CONCHRC_ROS_MESSAGE(StringMsg)
CONCHRC_ROS_MESSAGE(JointStateMsg)
CONCHRC_ROS_MESSAGE(JointCommandMsg)
CONCHRC_ROS_MESSAGE(EndEffectorCommandMsg)
CONCHRC_ROS_MESSAGE(EndEffectorStateMsg)
CONCHRC_ROS_MESSAGE(HeadPanCommandMsg)
CONCHRC_ROS_MESSAGE(TwistMsg)
CONCHRC_ROS_MESSAGE(OdometryMsg)
CONCHRC_ROS_MESSAGE(PoseStampedMsg)
CONCHRC_ROS_MESSAGE(ImuMsg)
CONCHRC_ROS_MESSAGE(ImageMsg)
CONCHRC_ROS_MESSAGE(JointPositionsMsg)
CONCHRC_ROS_MESSAGE(JointVelocitiesMsg)
#undef CONCHRC_ROS_MESSAGE

}  // namespace conchrc::bridge
