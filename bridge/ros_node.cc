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

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <map>

namespace conchrc::bridge {
namespace {

// roscpp allows one node per process.
std::atomic<bool> g_node_alive{false};

ros::Time ToRosTime(double seconds) {
  // ros::Time refuses negative times (it throws); unset stays zero
  return seconds > 0.0 ? ros::Time(seconds) : ros::Time();
}
double FromRosTime(const ros::Time& time) { return time.toSec(); }

void ToRos(const Header& in, std_msgs::Header* out) {
  out->stamp = ToRosTime(in.stamp);
  out->frame_id = in.frame_id;
}
void FromRos(const std_msgs::Header& in, Header* out) {
  out->stamp = FromRosTime(in.stamp);
  out->frame_id = in.frame_id;
}

template <typename Vector3>
void ToRos(const std::array<double, 3>& in, Vector3* out) {
  out->x = in[0];
  out->y = in[1];
  out->z = in[2];
}
template <typename Vector3>
void FromRos(const Vector3& in, std::array<double, 3>* out) {
  *out = {in.x, in.y, in.z};
}
void ToRos(const std::array<double, 4>& in, geometry_msgs::Quaternion* out) {
  out->w = in[0];
  out->x = in[1];
  out->y = in[2];
  out->z = in[3];
}
void FromRos(const geometry_msgs::Quaternion& in, std::array<double, 4>* out) {
  *out = {in.w, in.x, in.y, in.z};
}
template <typename Array, std::size_t N>
void CopyArray(const Array& in, std::array<double, N>* out) {
  for (std::size_t i = 0; i < N; ++i) (*out)[i] = in[i];
}

// Each plain message, its ROS type, and the two conversions.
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

void ToRos(const ClockMsg& in, rosgraph_msgs::Clock* out) { out->clock = ToRosTime(in.clock); }
void FromRos(const rosgraph_msgs::Clock& in, ClockMsg* out) { out->clock = FromRosTime(in.clock); }

void ToRos(const BoolMsg& in, std_msgs::Bool* out) { out->data = in.data; }
void FromRos(const std_msgs::Bool& in, BoolMsg* out) { out->data = in.data; }

void ToRos(const StringMsg& in, std_msgs::String* out) { out->data = in.data; }
void FromRos(const std_msgs::String& in, StringMsg* out) { out->data = in.data; }

void ToRos(const JointStateMsg& in, sensor_msgs::JointState* out) {
  ToRos(in.header, &out->header);
  out->name = in.name;
  out->position = in.position;
  out->velocity = in.velocity;
  out->effort = in.effort;
}
void FromRos(const sensor_msgs::JointState& in, JointStateMsg* out) {
  FromRos(in.header, &out->header);
  out->name = in.name;
  out->position = in.position;
  out->velocity = in.velocity;
  out->effort = in.effort;
}

void ToRos(const JointCommandMsg& in, baxter_core_msgs::JointCommand* out) {
  out->mode = in.mode;
  out->command = in.command;
  out->names = in.names;
}
void FromRos(const baxter_core_msgs::JointCommand& in, JointCommandMsg* out) {
  out->mode = in.mode;
  out->command = in.command;
  out->names = in.names;
}

void ToRos(const EndEffectorCommandMsg& in, baxter_core_msgs::EndEffectorCommand* out) {
  out->id = in.id;
  out->command = in.command;
  out->args = in.args;
  out->sender = in.sender;
  out->sequence = in.sequence;
}
void FromRos(const baxter_core_msgs::EndEffectorCommand& in, EndEffectorCommandMsg* out) {
  out->id = in.id;
  out->command = in.command;
  out->args = in.args;
  out->sender = in.sender;
  out->sequence = in.sequence;
}

void ToRos(const EndEffectorStateMsg& in, baxter_core_msgs::EndEffectorState* out) {
  out->timestamp = ToRosTime(in.timestamp);
  out->id = in.id;
  out->enabled = in.enabled;
  out->calibrated = in.calibrated;
  out->ready = in.ready;
  out->moving = in.moving;
  out->gripping = in.gripping;
  out->missed = in.missed;
  out->error = in.error;
  out->reverse = in.reverse;
  out->position = in.position;
  out->force = in.force;
  out->state = in.state;
  out->command = in.command;
  out->command_sender = in.command_sender;
  out->command_sequence = in.command_sequence;
}
void FromRos(const baxter_core_msgs::EndEffectorState& in, EndEffectorStateMsg* out) {
  out->timestamp = FromRosTime(in.timestamp);
  out->id = in.id;
  out->enabled = in.enabled;
  out->calibrated = in.calibrated;
  out->ready = in.ready;
  out->moving = in.moving;
  out->gripping = in.gripping;
  out->missed = in.missed;
  out->error = in.error;
  out->reverse = in.reverse;
  out->position = in.position;
  out->force = in.force;
  out->state = in.state;
  out->command = in.command;
  out->command_sender = in.command_sender;
  out->command_sequence = in.command_sequence;
}

void ToRos(const HeadPanCommandMsg& in, baxter_core_msgs::HeadPanCommand* out) {
  out->target = in.target;
  out->speed_ratio = in.speed_ratio;
  out->enable_pan_request = in.enable_pan_request;
}
void FromRos(const baxter_core_msgs::HeadPanCommand& in, HeadPanCommandMsg* out) {
  out->target = in.target;
  out->speed_ratio = in.speed_ratio;
  out->enable_pan_request = in.enable_pan_request;
}

void ToRos(const TwistMsg& in, geometry_msgs::Twist* out) {
  ToRos(in.linear, &out->linear);
  ToRos(in.angular, &out->angular);
}
void FromRos(const geometry_msgs::Twist& in, TwistMsg* out) {
  FromRos(in.linear, &out->linear);
  FromRos(in.angular, &out->angular);
}

void ToRos(const PoseMsg& in, geometry_msgs::Pose* out) {
  ToRos(in.position, &out->position);
  ToRos(in.orientation, &out->orientation);
}
void FromRos(const geometry_msgs::Pose& in, PoseMsg* out) {
  FromRos(in.position, &out->position);
  FromRos(in.orientation, &out->orientation);
}

void ToRos(const OdometryMsg& in, nav_msgs::Odometry* out) {
  ToRos(in.header, &out->header);
  out->child_frame_id = in.child_frame_id;
  ToRos(in.pose, &out->pose.pose);
  ToRos(in.twist, &out->twist.twist);
}
void FromRos(const nav_msgs::Odometry& in, OdometryMsg* out) {
  FromRos(in.header, &out->header);
  out->child_frame_id = in.child_frame_id;
  FromRos(in.pose.pose, &out->pose);
  FromRos(in.twist.twist, &out->twist);
}

void ToRos(const PoseStampedMsg& in, geometry_msgs::PoseStamped* out) {
  ToRos(in.header, &out->header);
  ToRos(in.pose, &out->pose);
}
void FromRos(const geometry_msgs::PoseStamped& in, PoseStampedMsg* out) {
  FromRos(in.header, &out->header);
  FromRos(in.pose, &out->pose);
}

void ToRos(const ImuMsg& in, sensor_msgs::Imu* out) {
  ToRos(in.header, &out->header);
  ToRos(in.orientation, &out->orientation);
  ToRos(in.angular_velocity, &out->angular_velocity);
  ToRos(in.linear_acceleration, &out->linear_acceleration);
  for (std::size_t i = 0; i < 9; ++i) {
    out->orientation_covariance[i] = in.orientation_covariance[i];
    out->angular_velocity_covariance[i] = in.angular_velocity_covariance[i];
    out->linear_acceleration_covariance[i] = in.linear_acceleration_covariance[i];
  }
}
void FromRos(const sensor_msgs::Imu& in, ImuMsg* out) {
  FromRos(in.header, &out->header);
  FromRos(in.orientation, &out->orientation);
  FromRos(in.angular_velocity, &out->angular_velocity);
  FromRos(in.linear_acceleration, &out->linear_acceleration);
  CopyArray(in.orientation_covariance, &out->orientation_covariance);
  CopyArray(in.angular_velocity_covariance, &out->angular_velocity_covariance);
  CopyArray(in.linear_acceleration_covariance, &out->linear_acceleration_covariance);
}

void ToRos(const ImageMsg& in, sensor_msgs::Image* out) {
  ToRos(in.header, &out->header);
  out->height = in.height;
  out->width = in.width;
  out->encoding = in.encoding;
  out->is_bigendian = in.is_bigendian;
  out->step = in.step;
  out->data = in.data;
}
void FromRos(const sensor_msgs::Image& in, ImageMsg* out) {
  FromRos(in.header, &out->header);
  out->height = in.height;
  out->width = in.width;
  out->encoding = in.encoding;
  out->is_bigendian = in.is_bigendian;
  out->step = in.step;
  out->data = in.data;
}

void ToRos(const PoisonMsg& in, brics_actuator::Poison* out) {
  out->originator = in.originator;
  out->description = in.description;
  out->qos = in.qos;
}
void FromRos(const brics_actuator::Poison& in, PoisonMsg* out) {
  out->originator = in.originator;
  out->description = in.description;
  out->qos = in.qos;
}
void ToRos(const std::vector<JointValueMsg>& in, std::vector<brics_actuator::JointValue>* out) {
  out->resize(in.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    (*out)[i].timeStamp = ToRosTime(in[i].time_stamp);
    (*out)[i].joint_uri = in[i].joint_uri;
    (*out)[i].unit = in[i].unit;
    (*out)[i].value = in[i].value;
  }
}
void FromRos(const std::vector<brics_actuator::JointValue>& in, std::vector<JointValueMsg>* out) {
  out->resize(in.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    (*out)[i].time_stamp = FromRosTime(in[i].timeStamp);
    (*out)[i].joint_uri = in[i].joint_uri;
    (*out)[i].unit = in[i].unit;
    (*out)[i].value = in[i].value;
  }
}
void ToRos(const JointPositionsMsg& in, brics_actuator::JointPositions* out) {
  ToRos(in.poison_stamp, &out->poisonStamp);
  ToRos(in.positions, &out->positions);
}
void FromRos(const brics_actuator::JointPositions& in, JointPositionsMsg* out) {
  FromRos(in.poisonStamp, &out->poison_stamp);
  FromRos(in.positions, &out->positions);
}
void ToRos(const JointVelocitiesMsg& in, brics_actuator::JointVelocities* out) {
  ToRos(in.poison_stamp, &out->poisonStamp);
  ToRos(in.velocities, &out->velocities);
}
void FromRos(const brics_actuator::JointVelocities& in, JointVelocitiesMsg* out) {
  FromRos(in.poisonStamp, &out->poison_stamp);
  FromRos(in.velocities, &out->velocities);
}

}  // namespace

template <typename Message>
struct Publisher<Message>::Impl {
  ros::Publisher publisher;
  std::string topic;
};

template <typename Message>
void Publisher<Message>::Publish(const Message& message) const {
  if (!impl_) return;
  typename RosType<Message>::type out;
  ToRos(message, &out);
  impl_->publisher.publish(out);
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
  return publisher;
}

template <typename Message>
Subscription RosNode::Subscribe(const std::string& topic, int queue_size,
                                std::function<void(const Message&)> callback) {
  using Ros = typename RosType<Message>::type;
  ros::SubscribeOptions options;
  options.template init<Ros>(topic, static_cast<uint32_t>(queue_size),
                             [callback](const boost::shared_ptr<const Ros>& in) {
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
CONCHRC_ROS_MESSAGE(TwistMsg)
CONCHRC_ROS_MESSAGE(OdometryMsg)
CONCHRC_ROS_MESSAGE(PoseStampedMsg)
CONCHRC_ROS_MESSAGE(ImuMsg)
CONCHRC_ROS_MESSAGE(ImageMsg)
CONCHRC_ROS_MESSAGE(JointPositionsMsg)
CONCHRC_ROS_MESSAGE(JointVelocitiesMsg)
#undef CONCHRC_ROS_MESSAGE

}  // namespace conchrc::bridge
