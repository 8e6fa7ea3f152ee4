// The test binary's one ROS setup: roscpp allows one node per process, so every test of the
// binary shares one rosmaster (on a free loopback port of its own) and one test node. Created by
// the first test that asks for it; torn down (node, then master) after the last test.
#ifndef CONCHRC_TESTS_BRIDGE_SHARED_ROS_H_
#define CONCHRC_TESTS_BRIDGE_SHARED_ROS_H_

#include <gtest/gtest.h>

#include <memory>

#include "bridge/ros_node.h"
#include "ros_test_env.h"
#include "temp_folder.h"

namespace conchrc::testing {

struct SharedRos {
  TempFolder folder;
  RosMaster master{folder.path() / "ros"};
  bridge::RosNode node{"conchrc_bridge_test", master.uri(), 30.0};

  // Spins the test node until `done()` or `seconds` of wall time (a bound for a broken run, not
  // a timing assertion: a loaded machine only takes longer).
  template <typename Predicate>
  bool SpinUntil(Predicate done, double seconds = 60.0) {
    for (int i = 0; i < static_cast<int>(seconds * 100) && !done(); ++i) node.SpinFor(0.01);
    return done();
  }
};

inline std::unique_ptr<SharedRos>& SharedRosSlot() {
  static std::unique_ptr<SharedRos> slot;
  return slot;
}

class SharedRosEnvironment : public ::testing::Environment {
 public:
  void TearDown() override { SharedRosSlot().reset(); }
};

// registered before main: gtest tears it down after the last test
inline ::testing::Environment* const kSharedRosEnvironment =
    ::testing::AddGlobalTestEnvironment(new SharedRosEnvironment);

inline SharedRos& Ros() {
  if (!SharedRosSlot()) SharedRosSlot() = std::make_unique<SharedRos>();
  return *SharedRosSlot();
}

}  // namespace conchrc::testing

#endif  // CONCHRC_TESTS_BRIDGE_SHARED_ROS_H_
