#include "twin/cell_config.h"

#include <gtest/gtest.h>

#include <string>

namespace conchrc::twin {
namespace {

std::string ErrorOf(const std::string& yaml) {
  try {
    ParseCellConfig(yaml, "cell.yaml", "");
  } catch (const CellConfigError& error) {
    return error.what();
  }
  return "";
}

TEST(CellConfigTest, DefaultsWithoutAnyKey) {
  const CellConfig config = ParseCellConfig("{}", "cell.yaml", "");
  EXPECT_DOUBLE_EQ(config.timestep, 0.002);
  EXPECT_EQ(config.objects.count, 4);
}

TEST(CellConfigTest, ReadsNestedValues) {
  const CellConfig config = ParseCellConfig(R"(
timestep: 0.001
robots:
  - name: baxter
    urdf: b.urdf
    position: [0, 0, 0.93]
    servo_gains: [{match: "_s0$", kp: 10, kv: 1}]
    home: {left_s1: -0.55}
objects: {count: 2, labels: [FAULTY, NA], seed: 9}
)",
                                            "cell.yaml", "/base");
  EXPECT_DOUBLE_EQ(config.timestep, 0.001);
  ASSERT_EQ(config.robots.size(), 1u);
  EXPECT_DOUBLE_EQ(config.robots[0].position.z(), 0.93);
  EXPECT_DOUBLE_EQ(config.robots[0].home.at("left_s1"), -0.55);
  EXPECT_EQ(config.objects.labels[1], "NA");
  EXPECT_EQ(config.objects.seed, 9u);
}

TEST(CellConfigTest, UnknownKeyNamesFileLineAndKey) {
  const std::string message = ErrorOf("timestep: 0.002\nobjects:\n  count: 2\n  colour: red\n");
  EXPECT_NE(message.find("cell.yaml:4"), std::string::npos) << message;
  EXPECT_NE(message.find("objects.colour"), std::string::npos) << message;
  EXPECT_NE(message.find("unknown key"), std::string::npos) << message;
}

TEST(CellConfigTest, OutOfRangeAndWrongTypesAreErrors) {
  EXPECT_NE(ErrorOf("objects: {count: 0}").find("objects.count"), std::string::npos);
  EXPECT_NE(ErrorOf("objects: {count: 500}").find("objects.count"), std::string::npos);
  EXPECT_NE(ErrorOf("timestep: fast").find("timestep: expected a number"), std::string::npos);
  EXPECT_NE(ErrorOf("objects: {count: 2, labels: [FAULTY]}").find("expected 2 labels"),
            std::string::npos);
  EXPECT_NE(ErrorOf("objects: {count: 1, labels: [BROKEN]}").find("unknown label 'BROKEN'"),
            std::string::npos);
  EXPECT_NE(ErrorOf("table: {size: [1, 2]}").find("table.size: expected a list of 3"),
            std::string::npos);
  EXPECT_NE(ErrorOf("robots: [{name: b}]").find("robots[0].urdf"), std::string::npos);
  EXPECT_NE(ErrorOf("key: [unclosed").find("cell.yaml:"), std::string::npos);
}

TEST(CellConfigTest, OverridesGoThroughTheSameValidation) {
  CellConfig config = ParseCellConfig("{}", "cell.yaml", "");
  ApplyOverride(&config, "objects.labels=FAULTY,NON_FAULTY");
  EXPECT_EQ(config.objects.count, 2);
  EXPECT_EQ(config.objects.labels[1], "NON_FAULTY");
  ApplyOverride(&config, "objects.seed=42");
  EXPECT_EQ(config.objects.seed, 42u);
  EXPECT_THROW(ApplyOverride(&config, "objects.count=0"), CellConfigError);
  EXPECT_THROW(ApplyOverride(&config, "objects.paint=blue"), CellConfigError);
  EXPECT_THROW(ApplyOverride(&config, "novalue"), CellConfigError);
}

// The objects' surface: QR tags (the default) or a rendered wood surface with or without
// defects, where an NA label means nothing.
TEST(CellConfigTest, SurfaceIsTagOrVisualAndVisualRejectsNa) {
  EXPECT_EQ(ParseCellConfig("{}", "cell.yaml", "").objects.surface, "tag");
  CellConfig config = ParseCellConfig("{}", "cell.yaml", "");
  ApplyOverride(&config, "objects.surface=visual");
  EXPECT_EQ(config.objects.surface, "visual");
  EXPECT_NE(ErrorOf("objects: {surface: paint}").find("objects.surface: expected tag or visual"),
            std::string::npos);
  EXPECT_NE(ErrorOf("objects: {surface: visual, count: 2, labels: [FAULTY, NA]}")
                .find("objects.labels: NA has no visual meaning"),
            std::string::npos);
}

}  // namespace
}  // namespace conchrc::twin
