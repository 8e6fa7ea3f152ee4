// The one place ROS 1 lives: a roscpp node with typed publishers and subscribers of plain C++
// messages (bridge/ros_messages.h). Everything else of the bridge (serve-ros, the bridge, their
// tests) talks ROS through this, so no ROS type leaks into the project.
//
// Why a wall between ROS and the rest (and not just "include <ros/ros.h>"): Debian 12's roscpp
// (1.15, roscpp_core 0.7) does not compile as C++20 (ros/serialization.h uses
// std::allocator<T>::rebind, removed in C++20; fixed upstream in roscpp_core PR 124, never
// released), while the project is C++20. The implementation (ros_node.cc) is compiled as C++17
// in its own library; this header and ros_messages.h are valid C++17 and C++20.
//
// Threads: roscpp's own threads do the network I/O; every subscriber callback runs on the thread
// that calls Spin(), at the point it calls it (a private callback queue), so the owner of the
// twin's mjData handles messages at step boundaries (MuJoCo simulate's pattern). Publishing is
// thread-safe.
//
// The bytes: roscpp carries the frames (TCPROS) under the ROS types' data type, MD5 and
// definition; bridge/ros_wire.h turns them into the plain messages and back, with bounds.
//
// One node per process (roscpp's rule): constructing a second RosNode while one lives aborts.
#ifndef CONCHRC_BRIDGE_ROS_NODE_H_
#define CONCHRC_BRIDGE_ROS_NODE_H_

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "bridge/bag_writer.h"
#include "bridge/ros_messages.h"
#include "bridge/ros_wire.h"

namespace conchrc::bridge {

// The node could not start (no master at ROS_MASTER_URI within the wait, a bad name).
class RosError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A publisher of one plain message type on one topic. Cheap to copy (shared handle); default
// constructed it publishes nothing. Message types: those of ros_messages.h.
template <typename Message>
class Publisher {
 public:
  Publisher() = default;
  void Publish(const Message& message) const;
  // Subscribers connected now.
  int subscribers() const;
  const std::string& topic() const;
  struct Impl;

 private:
  friend class RosNode;
  std::shared_ptr<Impl> impl_;
};

// Keeps a subscription alive; destroying (or Reset) unsubscribes.
class Subscription {
 public:
  Subscription() = default;
  void Reset() { impl_.reset(); }
  // Publishers connected now.
  int publishers() const;
  // Frames whose bytes were not a message of the subscribed type (bridge/ros_wire.h), dropped
  // before the callback: how many, and the last one's error (its topic set).
  long long malformed() const;
  std::optional<WireError> last_malformed() const;
  struct Impl;

 private:
  friend class RosNode;
  std::shared_ptr<Impl> impl_;
};

class RosNode {
 public:
  // Starts roscpp as node `name` ("conchrc_serve_ros", no slash), talking to the master at
  // `master_uri`
  // ("" : the ROS_MASTER_URI environment variable, roscpp's default), without roscpp's SIGINT
  // handler (the caller's signal handling stays in charge). Waits up to `wait_for_master`
  // seconds of wall time for the master (0: no wait); throws RosError when it is not there.
  RosNode(const std::string& name, const std::string& master_uri = "",
          double wait_for_master = 5.0);
  ~RosNode();  // shuts roscpp down
  RosNode(const RosNode&) = delete;
  RosNode& operator=(const RosNode&) = delete;

  template <typename Message>
  Publisher<Message> Advertise(const std::string& topic, int queue_size = 10, bool latch = false);

  // `callback` runs inside Spin(), once per message received on `topic` since the last Spin.
  // The bytes are decoded by bridge/ros_wire.h (every length checked before anything is
  // allocated); a malformed frame never reaches `callback`: it is dropped, counted
  // (Subscription::malformed, RosNode::malformed) and, the first on each subscription, logged
  // to stderr with its topic, type and field.
  template <typename Message>
  Subscription Subscribe(const std::string& topic, int queue_size,
                         std::function<void(const Message&)> callback);

  // Runs the callbacks of every message received so far (never blocks).
  void Spin();
  // Runs callbacks as they come for up to `seconds` of wall time (tests waiting for messages).
  void SpinFor(double seconds);

  // [s] the ROS clock now: simulated time from /clock when /use_sim_time was set at the node's
  // start (0 until the first /clock message), else wall time.
  double Now() const;
  // Whether the node runs on /clock (/use_sim_time was set when it started).
  bool SimTime() const;

  // Whether roscpp is running and the master answers now.
  bool ok() const;
  bool MasterReachable() const;
  // Malformed frames dropped by every subscription of the node so far.
  long long malformed() const;

  // Parameters on the master (e.g. "/use_sim_time").
  void SetParam(const std::string& key, bool value);
  void SetParam(const std::string& key, double value);
  bool GetParam(const std::string& key, bool* value) const;

  // The name the node resolves `topic` to (relative names go into the node's namespace).
  std::string Resolve(const std::string& topic) const;

  // Records every message the node publishes or receives from now on into a ROS bag at `path`
  // (bridge/bag_writer.h), stamped with the wall time of publishing or receipt (as `rosbag
  // record` stamps them; the messages keep their own stamps). Throws BagError naming the file.
  void RecordBag(const std::string& path);
  // Finishes the bag (its index; the file appears under its name only now) and returns the
  // number of messages in it. Throws BagError if a write failed; the partial file is removed
  // then. Without a bag: 0.
  std::uint64_t FinishBag();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace conchrc::bridge

#endif  // CONCHRC_BRIDGE_ROS_NODE_H_
