// `conchrc bridge` over a real rosmaster with `conchrc serve-ros` as the robots: SIGTERM and a
// lost master stop the robots first, then the run folder is written.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "bridge/ros_messages.h"
#include "bridge/ros_node.h"
#include "control/velocity_limits.h"
#include "ros_test_env.h"
#include "temp_folder.h"

namespace conchrc::bridge {
namespace {

using conchrc::testing::ChildProcess;
using nlohmann::json;

std::vector<json> ReadEvents(const std::filesystem::path& file) {
  std::vector<json> events;
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);) {
    if (!line.empty()) events.push_back(json::parse(line));
  }
  return events;
}

// serve-ros (no operator, no camera) and a bridge driving it, watched until the youBot's base is
// commanded to move (the run's first action).
class BridgeStopTest : public ::testing::Test {
 protected:
  void StartUntilTheBaseMoves() {
    master_ = std::make_unique<conchrc::testing::RosMaster>(folder_.path() / "ros");
    bridge_file_ = (folder_.path() / "bridge.yaml").string();
    // one object: the motion-capture bodies the cell has
    std::ofstream(bridge_file_) << "real_time_factor: 1.0\nmotion_capture:\n  bodies:\n"
                                   "    object_0: object_0\n    faulty_box: faulty_box\n"
                                   "    non_faulty_box: non_faulty_box\n";
    robots_.Start({CONCHRC_EXECUTABLE, "serve-ros", "--bridge", bridge_file_, "--no-camera",
                   "--set", "objects.count=1"},
                  (folder_.path() / "serve-ros.log").string());
    node_ = std::make_unique<RosNode>("conchrc_bridge_stop_test", master_->uri(), 30.0);
    twists_ = node_->Subscribe<TwistMsg>("cmd_vel", 1000, [this](const TwistMsg& m) {
      last_ = m;
      ++count_;
      if (std::abs(m.linear[0]) + std::abs(m.linear[1]) + std::abs(m.angular[2]) > 0.01) {
        ++moving_;
      }
    });
    bridge_.Start({CONCHRC_EXECUTABLE, "bridge", "--bridge", bridge_file_, "--set",
                   "objects.count=1", "--out", (folder_.path() / "run").string()},
                  (folder_.path() / "bridge.log").string());
    for (int i = 0; i < 60000 && moving_ < 20 && bridge_.running(); ++i) node_->SpinFor(0.01);
    ASSERT_GE(moving_, 20) << "the base never moved; see " << folder_.path() / "bridge.log";
  }
  // The bridge's end: exit status, and the last cmd_vel it sent.
  void ExpectStoppedAndWritten(int status, int code, const std::string& run_status) {
    node_->SpinFor(0.3);
    ASSERT_TRUE(WIFEXITED(status)) << "see " << folder_.path() / "bridge.log";
    EXPECT_EQ(WEXITSTATUS(status), code) << "see " << folder_.path() / "bridge.log";
    EXPECT_EQ(last_.linear[0], 0.0);
    EXPECT_EQ(last_.linear[1], 0.0);
    EXPECT_EQ(last_.angular[2], 0.0);
    const std::vector<json> events = ReadEvents(folder_.path() / "run" / "events.jsonl");
    ASSERT_FALSE(events.empty());
    EXPECT_EQ(events.back()["type"], "run_finished");
    EXPECT_EQ(events.back()["status"], run_status);
    EXPECT_TRUE(std::filesystem::exists(folder_.path() / "run" / "summary.json"));
  }

  conchrc::testing::TempFolder folder_;
  std::unique_ptr<conchrc::testing::RosMaster> master_;
  std::string bridge_file_;
  ChildProcess robots_, bridge_;
  std::unique_ptr<RosNode> node_;
  Subscription twists_;
  TwistMsg last_;
  long long count_ = 0, moving_ = 0;
};

TEST_F(BridgeStopTest, SigtermStopsTheRobotsThenWritesTheRunFolder) {
  StartUntilTheBaseMoves();
  const int status = bridge_.Stop(std::chrono::milliseconds(20000));  // SIGTERM
  ExpectStoppedAndWritten(status, 128 + SIGTERM, "interrupted");
}

TEST_F(BridgeStopTest, ALostMasterStopsTheRobotsThenEndsTheRunAsStalled) {
  StartUntilTheBaseMoves();
  master_->process().Stop();
  for (int i = 0; i < 3000 && bridge_.running(); ++i) node_->SpinFor(0.01);
  const int status = bridge_.Stop(std::chrono::milliseconds(20000));
  ExpectStoppedAndWritten(status, 3, "stalled");
  const std::vector<json> events = ReadEvents(folder_.path() / "run" / "events.jsonl");
  EXPECT_NE(events.back()["reason"].get<std::string>().find("lost the ROS master"),
            std::string::npos);
}

}  // namespace
}  // namespace conchrc::bridge
