// What ROS's own bag reader (Debian's python3-rosbag, through tests/bridge/bag_reader.py) makes
// of a bag file: per topic its type and count, the messages' data fields, whether times are in
// order. The JSON is discarded (is_discarded()) when the reader failed; its output is then in the
// test's failure message.
#ifndef CONCHRC_TESTS_BRIDGE_BAG_READER_H_
#define CONCHRC_TESTS_BRIDGE_BAG_READER_H_

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace conchrc::testing {

inline nlohmann::json ReadWithRosbag(const std::filesystem::path& bag) {
  const std::string command =
      std::string("/usr/bin/python3 ") + CONCHRC_BAG_READER + " '" + bag.string() + "' 2>&1";
  std::FILE* pipe = ::popen(command.c_str(), "r");
  std::string out;
  char buffer[4096];
  while (const std::size_t n = std::fread(buffer, 1, sizeof buffer, pipe)) out.append(buffer, n);
  EXPECT_EQ(::pclose(pipe), 0) << out;
  return nlohmann::json::parse(out, nullptr, /*allow_exceptions=*/false);
}

}  // namespace conchrc::testing

#endif  // CONCHRC_TESTS_BRIDGE_BAG_READER_H_
