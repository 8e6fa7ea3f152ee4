// Compiled as C++17 (see ros_node.h): the only translation unit of the bridge library that
// includes roscpp and the message headers.
#include "bridge/ros_node.h"

#include <baxter_core_msgs/AssemblyState.h>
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

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <mutex>
#include <optional>
#include <vector>

#include "bridge/ros_wire.h"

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
CONCHRC_ROS_TYPE(AssemblyStateMsg, baxter_core_msgs::AssemblyState)
CONCHRC_ROS_TYPE(TwistMsg, geometry_msgs::Twist)
CONCHRC_ROS_TYPE(OdometryMsg, nav_msgs::Odometry)
CONCHRC_ROS_TYPE(PoseStampedMsg, geometry_msgs::PoseStamped)
CONCHRC_ROS_TYPE(ImuMsg, sensor_msgs::Imu)
CONCHRC_ROS_TYPE(ImageMsg, sensor_msgs::Image)
CONCHRC_ROS_TYPE(JointPositionsMsg, brics_actuator::JointPositions)
CONCHRC_ROS_TYPE(JointVelocitiesMsg, brics_actuator::JointVelocities)
#undef CONCHRC_ROS_TYPE

// A plain message as roscpp carries it (the type Publisher and Subscribe hand roscpp): the
// frame body's bytes and, received, what bridge/ros_wire.h's bounded decoder made of them or why
// it could not. roscpp sees the ROS type's data type, MD5 and definition (the traits below), so
// publishers and subscribers of the real types connect as before; its serializer for this type
// copies the bytes, and decoding never throws into roscpp's callback queue.
template <typename Plain>
struct Wire {
  std::vector<std::uint8_t> bytes;  // kept received too: the bag records what came in
  Plain message;
  std::optional<WireError> error;
};

}  // namespace
}  // namespace conchrc::bridge

namespace ros {
namespace message_traits {
#define CONCHRC_WIRE_TRAIT(Trait)                                                     \
  template <typename Plain>                                                           \
  struct Trait<conchrc::bridge::Wire<Plain>> {                                        \
    using Ros = typename conchrc::bridge::RosType<Plain>::type;                       \
    static const char* value() { return Trait<Ros>::value(); }                        \
    static const char* value(const conchrc::bridge::Wire<Plain>&) { return value(); } \
  };
CONCHRC_WIRE_TRAIT(MD5Sum)
CONCHRC_WIRE_TRAIT(DataType)
CONCHRC_WIRE_TRAIT(Definition)
#undef CONCHRC_WIRE_TRAIT
// roscpp writes the sequence number into a published header itself
template <typename Plain>
struct HasHeader<conchrc::bridge::Wire<Plain>>
    : HasHeader<typename conchrc::bridge::RosType<Plain>::type> {};
}  // namespace message_traits

namespace serialization {
template <typename Plain>
struct Serializer<conchrc::bridge::Wire<Plain>> {
  template <typename Stream>
  inline static void write(Stream& stream, const conchrc::bridge::Wire<Plain>& wire) {
    const auto size = static_cast<uint32_t>(wire.bytes.size());
    std::memcpy(stream.advance(size), wire.bytes.data(), size);
  }
  // roscpp hands the whole frame body: all of it is the message (trailing bytes are an error)
  template <typename Stream>
  inline static void read(Stream& stream, conchrc::bridge::Wire<Plain>& wire) {
    const uint32_t size = stream.getLength();
    const std::uint8_t* data = stream.getData();
    wire.bytes.assign(data, data + size);
    wire.error = conchrc::bridge::DecodeWire(data, size, &wire.message);
    stream.advance(size);
  }
  inline static uint32_t serializedLength(const conchrc::bridge::Wire<Plain>& wire) {
    return static_cast<uint32_t>(wire.bytes.size());
  }
};
}  // namespace serialization
}  // namespace ros

namespace conchrc::bridge {
namespace {

// The node's bag, shared by its publishers and subscriptions (publishing is thread-safe).
class BagRecorder {
 public:
  void Open(const std::string& path) {
    std::lock_guard<std::mutex> lock(mutex_);
    bag_ = std::make_unique<BagWriter>(path);
    connections_.clear();
    failure_.clear();
  }
  // One message's frame body on `topic`, of the ROS type behind `Plain`.
  template <typename Plain>
  void Record(const std::string& topic, const std::vector<std::uint8_t>& bytes) {
    using Ros = typename RosType<Plain>::type;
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
    const ros::WallTime now = ros::WallTime::now();
    try {
      bag_->Write(found->second, {now.sec, now.nsec}, bytes.data(), bytes.size());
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
  Wire<Message> out;
  EncodeWire(message, &out.bytes);
  impl_->publisher.publish(out);
  impl_->recorder->template Record<Message>(impl_->topic, out.bytes);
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

// The frames a subscription dropped as malformed (counted from the callback queue's thread,
// read from any).
struct MalformedCount {
  std::atomic<long long> count{0};
  mutable std::mutex mutex;
  std::optional<WireError> last;
};

struct Subscription::Impl {
  ros::Subscriber subscriber;
  std::shared_ptr<MalformedCount> malformed = std::make_shared<MalformedCount>();
};

int Subscription::publishers() const {
  return impl_ ? static_cast<int>(impl_->subscriber.getNumPublishers()) : 0;
}

long long Subscription::malformed() const { return impl_ ? impl_->malformed->count.load() : 0; }

std::optional<WireError> Subscription::last_malformed() const {
  if (!impl_) return std::nullopt;
  std::lock_guard<std::mutex> lock(impl_->malformed->mutex);
  return impl_->malformed->last;
}

struct RosNode::Impl {
  ros::CallbackQueue queue;
  std::unique_ptr<ros::NodeHandle> handle;
  std::shared_ptr<BagRecorder> recorder = std::make_shared<BagRecorder>();
  Subscription clock_recording;         // roscpp reads /clock itself: the bag's own subscription
  std::atomic<long long> malformed{0};  // every subscription's, since the node started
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
  Subscription subscription;
  subscription.impl_ = std::make_shared<Subscription::Impl>();
  const std::string resolved = impl_->handle->resolveName(topic);
  ros::SubscribeOptions options;
  options.template init<Wire<Message>>(
      topic, static_cast<uint32_t>(queue_size),
      [callback, recorder = impl_->recorder, resolved, malformed = subscription.impl_->malformed,
       total = &impl_->malformed](const boost::shared_ptr<const Wire<Message>>& in) {
        if (in->error) {
          // dropped and counted; logged once per subscription, so that a flood of bad frames
          // does not flood the log
          WireError error = *in->error;
          error.topic = resolved;
          ++*total;
          if (malformed->count++ == 0) {
            std::fprintf(stderr,
                         "conchrc: dropped a malformed message (the next ones on this topic are "
                         "counted, not logged): %s\n",
                         ToString(error).c_str());
          }
          std::lock_guard<std::mutex> lock(malformed->mutex);
          malformed->last = std::move(error);
          return;
        }
        recorder->template Record<Message>(resolved, in->bytes);
        callback(in->message);
      });
  options.callback_queue = &impl_->queue;
  options.transport_hints = ros::TransportHints().tcpNoDelay();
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

long long RosNode::malformed() const { return impl_->malformed.load(); }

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

// The message types of ros_messages.h, instantiated here (the only place that knows ROS).
#define CONCHRC_ROS_MESSAGE(Plain)                                                    \
  template class Publisher<Plain>;                                                    \
  template Publisher<Plain> RosNode::Advertise<Plain>(const std::string&, int, bool); \
  template Subscription RosNode::Subscribe<Plain>(const std::string&, int,            \
                                                  std::function<void(const Plain&)>);
CONCHRC_ROS_MESSAGE(ClockMsg)
CONCHRC_ROS_MESSAGE(BoolMsg)
CONCHRC_ROS_MESSAGE(StringMsg)
CONCHRC_ROS_MESSAGE(JointStateMsg)
CONCHRC_ROS_MESSAGE(JointCommandMsg)
CONCHRC_ROS_MESSAGE(EndEffectorCommandMsg)
CONCHRC_ROS_MESSAGE(EndEffectorStateMsg)
CONCHRC_ROS_MESSAGE(HeadPanCommandMsg)
CONCHRC_ROS_MESSAGE(AssemblyStateMsg)
CONCHRC_ROS_MESSAGE(TwistMsg)
CONCHRC_ROS_MESSAGE(OdometryMsg)
CONCHRC_ROS_MESSAGE(PoseStampedMsg)
CONCHRC_ROS_MESSAGE(ImuMsg)
CONCHRC_ROS_MESSAGE(ImageMsg)
CONCHRC_ROS_MESSAGE(JointPositionsMsg)
CONCHRC_ROS_MESSAGE(JointVelocitiesMsg)
#undef CONCHRC_ROS_MESSAGE

}  // namespace conchrc::bridge
