#include "app/report/manifest.h"

#include <gtest/gtest.h>

#include "app/report/event_log.h"

namespace conchrc::report {
namespace {

using nlohmann::json;

RunRecord TestRun(std::uint64_t seed, const std::string& hash) {
  RunRecord run;
  run.seed = seed;
  run.mode = report::PlanningMode::kConcurrent;
  run.model_hash = hash;
  run.events_file = "events-" + std::to_string(seed) + ".jsonl";
  return run;
}

TEST(Manifest, RecordsConfigurationVersionsAndModelHash) {
  const json config = {{"objects", 4}, {"faults", {{"grasp", 0.1}}}};
  const json manifest =
      MakeManifest(config, {TestRun(1, "abc"), TestRun(2, "abc")}, {{"seeds", {1, 2}}});
  EXPECT_EQ(manifest["format"], "conchrc-manifest/1");
  EXPECT_EQ(manifest["config"], config);
  EXPECT_EQ(manifest["project_version"], ProjectVersion());
  EXPECT_FALSE(ProjectVersion().empty());
  // Debian 12 ships MuJoCo 2.2.2: mj_versionString "2.2.2", mj_version 222.
  EXPECT_EQ(manifest["mujoco_version"], MujocoVersion());
  EXPECT_NE(MujocoVersion().find('.'), std::string::npos);
  EXPECT_GT(manifest["mujoco_version_number"].get<int>(), 200);
  EXPECT_EQ(manifest["model_hash"], "abc");
  ASSERT_EQ(manifest["runs"].size(), 2u);
  EXPECT_EQ(manifest["runs"][1]["events"], "events-2.jsonl");
  // Different models per run: no single hash.
  EXPECT_TRUE(MakeManifest(config, {TestRun(1, "a"), TestRun(2, "b")}, {})["model_hash"].is_null());
}

TEST(Manifest, SameConfigurationIgnoresOnlyTheSeed) {
  const json a = MakeManifest({{"objects", 4}, {"seed", 1}}, {TestRun(1, "h")}, {});
  const json b = MakeManifest({{"objects", 4}, {"seed", 9}}, {TestRun(9, "h")}, {});
  EXPECT_NO_THROW(RequireSameConfiguration(a, "a", b, "b"));
  const json c = MakeManifest({{"objects", 5}, {"seed", 1}}, {TestRun(1, "h")}, {});
  EXPECT_THROW(RequireSameConfiguration(a, "a", c, "c"), ReportFileError);
  const json d = MakeManifest({{"objects", 4}, {"seed", 1}}, {TestRun(1, "other")}, {});
  EXPECT_THROW(RequireSameConfiguration(a, "a", d, "d"), ReportFileError);
  // another seed draws another placement: its model may differ
  const json e = MakeManifest({{"objects", 4}, {"seed", 2}}, {TestRun(2, "other")}, {});
  EXPECT_NO_THROW(RequireSameConfiguration(a, "a", e, "e"));
}

}  // namespace
}  // namespace conchrc::report
