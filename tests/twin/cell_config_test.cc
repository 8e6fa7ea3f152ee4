#include "twin/cell_config.h"

#include <gtest/gtest.h>

#include <string>

#include "tests/twin/cell_config_error.h"

namespace conchrc::twin {
namespace {

std::string ErrorOf(const std::string& yaml) { return testing::CellConfigErrorOf(yaml); }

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
  EXPECT_EQ(config.objects.labels[1], perception::InspectionLabel::kNa);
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
  EXPECT_EQ(config.objects.labels[1], perception::InspectionLabel::kNonFaulty);
  ApplyOverride(&config, "objects.seed=42");
  EXPECT_EQ(config.objects.seed, 42u);
  EXPECT_THROW(ApplyOverride(&config, "objects.count=0"), CellConfigError);
  EXPECT_THROW(ApplyOverride(&config, "objects.paint=blue"), CellConfigError);
  EXPECT_THROW(ApplyOverride(&config, "novalue"), CellConfigError);
}

// The objects' surface: QR tags (the default) or a rendered wood surface with or without
// defects, where an NA label means nothing.
TEST(CellConfigTest, SurfaceIsTagOrVisualAndVisualRejectsNa) {
  EXPECT_EQ(ParseCellConfig("{}", "cell.yaml", "").objects.surface, ObjectSurface::kTag);
  CellConfig config = ParseCellConfig("{}", "cell.yaml", "");
  ApplyOverride(&config, "objects.surface=visual");
  EXPECT_EQ(config.objects.surface, ObjectSurface::kVisual);
  EXPECT_EQ(ToString(config.objects.surface), "visual");
  EXPECT_NE(ErrorOf("objects: {surface: paint}").find("objects.surface: expected tag or visual"),
            std::string::npos);
  EXPECT_NE(ErrorOf("objects: {surface: visual, count: 2, labels: [FAULTY, NA]}")
                .find("objects.labels: NA has no visual meaning"),
            std::string::npos);
}

// Issue 20: inputs that were accepted silently or failed with "internal error".
TEST(CellConfigTest, ListsWhereAValueIsExpectedNameTheKey) {
  const std::string nested = ErrorOf("objects: {count: 1, labels: [[NA]]}");
  EXPECT_NE(nested.find("cell.yaml:1: objects.labels: expected a list of labels"),
            std::string::npos)
      << nested;
  const std::string list = ErrorOf("timestep: [0.002]");
  EXPECT_NE(list.find("timestep: expected a number, got a list or mapping"), std::string::npos)
      << list;
  EXPECT_NE(ErrorOf("objects: {surface: {a: 1}}").find("objects.surface"), std::string::npos);
  CellConfig config = ParseCellConfig("{}", "cell.yaml", "");
  EXPECT_THROW(ApplyOverride(&config, "objects.labels=[NA]"), CellConfigError);
}

TEST(CellConfigTest, EmptyLabelListIsAnError) {
  EXPECT_NE(ErrorOf("objects: {labels: []}").find("objects.labels: expected at least one label"),
            std::string::npos);
  CellConfig config = ParseCellConfig("{}", "cell.yaml", "");
  EXPECT_THROW(ApplyOverride(&config, "objects.labels="), CellConfigError);
  EXPECT_EQ(config.objects.count, 4);
}

TEST(CellConfigTest, NonFiniteNumbersAreErrors) {
  EXPECT_NE(ErrorOf("table: {position: [0, .inf, 0]}")
                .find("table.position: expected a list of 3 finite numbers"),
            std::string::npos);
  EXPECT_NE(ErrorOf("table: {size: [.nan, 1, 1]}").find("table.size"), std::string::npos);
  const std::string home = ErrorOf("robots: [{name: b, urdf: b.urdf, home: {left_s1: .nan}}]");
  EXPECT_NE(home.find("robots[0].home.left_s1: expected a finite number"), std::string::npos)
      << home;
  // ranges print short bounds, not 300 digits
  const std::string range = ErrorOf("timestep: 1e300");
  EXPECT_NE(range.find("expected a number in [0.0001, 0.01]"), std::string::npos) << range;
}

TEST(CellConfigTest, DuplicateKeysAreErrors) {
  const std::string top = ErrorOf("timestep: 0.002\ntimestep: 0.001\n");
  EXPECT_NE(top.find("cell.yaml:2: timestep: duplicate key (first at line 1)"), std::string::npos)
      << top;
  const std::string nested = ErrorOf("objects:\n  count: 2\n  count: 3\n");
  EXPECT_NE(nested.find("cell.yaml:3: objects.count: duplicate key"), std::string::npos) << nested;
  const std::string home =
      ErrorOf("robots: [{name: b, urdf: b.urdf, home: {left_s1: 0, left_s1: 1}}]");
  EXPECT_NE(home.find("robots[0].home.left_s1: duplicate key"), std::string::npos) << home;
}

TEST(CellConfigTest, TwoRobotsOfOneNameAreAnError) {
  const std::string message =
      ErrorOf("robots:\n  - {name: baxter, urdf: a.urdf}\n  - {name: baxter, urdf: b.urdf}\n");
  EXPECT_NE(message.find("robots[1].name: a second robot named 'baxter'"), std::string::npos)
      << message;
}

TEST(CellConfigTest, NegativeSeedIsAnErrorNotTwoToThe64) {
  EXPECT_NE(ErrorOf("objects: {seed: -1}").find("objects.seed: expected a non-negative integer"),
            std::string::npos);
}

// A count override after labels redraws the labels from the seed (documented in
// cell_config.h): the shipped cell lists four labels and `--set objects.count=2` must work.
TEST(CellConfigTest, CountOverrideRedrawsTheLabels) {
  CellConfig config = ParseCellConfig("objects: {count: 2, labels: [FAULTY, NA]}", "c.yaml", "");
  ApplyOverride(&config, "objects.count=3");
  EXPECT_EQ(config.objects.count, 3);
  EXPECT_TRUE(config.objects.labels.empty());
}

TEST(CellConfigTest, DevicesAndFoldersAreNoCellFiles) {
  for (const char* path : {"/dev/zero", "/tmp", "/no/such/cell.yaml"}) {
    try {
      LoadCellConfig(path);
      ADD_FAILURE() << path << " was accepted";
    } catch (const CellConfigError& error) {
      EXPECT_NE(std::string(error.what()).find(std::string(path) + ": cannot open the cell file"),
                std::string::npos)
          << error.what();
    }
  }
}

// CR-only line ends (and a UTF-8 byte-order mark) read as ordinary lines, with right line numbers.
TEST(CellConfigTest, CrOnlyLineEndsAndAByteOrderMarkAreRead) {
  const CellConfig config =
      ParseCellConfig("\xEF\xBB\xBFtimestep: 0.001\robjects:\r  count: 2\r", "cell.yaml", "");
  EXPECT_DOUBLE_EQ(config.timestep, 0.001);
  EXPECT_EQ(config.objects.count, 2);
  const std::string message = ErrorOf("timestep: 0.001\robjects:\r  colour: red\r");
  EXPECT_NE(message.find("cell.yaml:3: objects.colour: unknown key"), std::string::npos) << message;
}

}  // namespace
}  // namespace conchrc::twin
