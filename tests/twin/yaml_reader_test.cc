// twin/yaml_reader.h: the mapping walker of the cell, scenario and bridge files. Regression tests
// for what fuzz/cell_fuzz.cc found (issue 20): a mapping key that is a list or a mapping, not a
// name, threw yaml-cpp's TypedBadConversion ("bad conversion", no file named) out of
// ParseCellConfig, i.e. exit 1 "internal error" for bad input. Each case is now a ConfigError
// (std::invalid_argument, exit 2) naming the file, line and key.
#include "twin/yaml_reader.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <stdexcept>
#include <string>

#include "twin/cell_config.h"

namespace conchrc::twin {
namespace {

std::string CellErrorOf(const std::string& yaml) {
  try {
    ParseCellConfig(yaml, "cell.yaml", "");
  } catch (const CellConfigError& error) {
    return error.what();
  }
  return "";
}

// The fuzzer's input, reduced: in a flow mapping, `!position: [..]` is a tag and then a list as
// a key.
TEST(YamlReaderTest, AListAsKeyInABoxNamesTheFileLineAndBox) {
  const std::string message = CellErrorOf(
      "boxes:\n"
      "  - {name: a, position: [0, 0, 0], size: [0.3, 0.3, 0.6]}\n"
      "  - {name: b,!position: [0.45, 0.78, 0], size: [0.3, 0.3, 0.6]}\n");
  EXPECT_EQ(message,
            "cell.yaml:3: boxes[1]: expected a name as key (got a list, a mapping or an empty "
            "key)");
}

TEST(YamlReaderTest, AMappingAsKeyAtTheTopLevelIsNamed) {
  EXPECT_EQ(CellErrorOf("timestep: 0.002\n{a: 1}: 2\n"),
            "cell.yaml:2: top level: expected a name as key (got a list, a mapping or an empty "
            "key)");
}

TEST(YamlReaderTest, AListAsAHomeJointOrSiteNameIsNamed) {
  const std::string robot = "robots:\n  - name: r\n    urdf: r.urdf\n";
  EXPECT_NE(CellErrorOf(robot + "    home: {[j1]: 0.5}\n")
                .find("cell.yaml:4: robots[0].home: "
                      "expected a name as key"),
            std::string::npos);
  EXPECT_NE(CellErrorOf(robot + "    sites:\n      ? [grip]\n      : link\n")
                .find("cell.yaml:5: robots[0].sites: expected a name as key"),
            std::string::npos);
}

TEST(YamlReaderTest, AnEmptyKeyIsNamedToo) {
  EXPECT_NE(CellErrorOf("table:\n  ? \n  : 1\n").find(": table: expected a name as key"),
            std::string::npos);
}

TEST(YamlReaderTest, TheErrorIsBadInput) {
  const YAML::Node node = YAML::Load("{[1]: 2}");
  EXPECT_THROW(YamlReader(node, "f.yaml", "x"), std::invalid_argument);
}

}  // namespace
}  // namespace conchrc::twin
