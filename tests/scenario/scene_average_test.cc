// Scene perception's averaging of poses at rest (app::SceneFeed over perception::StaticPoseFilter):
// the knowledge base's error shrinks as the samples averaged grow.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "app/scenario/execution_adapter.h"
#include "app/scenario/scenario_config.h"
#include "control/knowledge.h"
#include "twin/cell.h"
#include "twin/physics_loop.h"
#include "twin/yaml_reader.h"

namespace conchrc::app {
namespace {

// The per-axis sd of the knowledge base's object_0 position against the truth over `samples`
// groundings, after `settle` samples (the window filling), at 5 mm of noise.
double GroundingSd(const std::string& average, int settle, int samples) {
  twin::CellConfig cell_config = twin::LoadCellConfig(twin::DefaultCellPath());
  twin::ApplyOverride(&cell_config, "objects.labels=FAULTY");
  const twin::Cell cell = twin::Cell::Build(cell_config);
  twin::PhysicsLoop loop(cell);
  ScenarioConfig config = LoadScenarioConfig("");
  for (const std::string& assignment :
       {std::string("scene.position_noise=0.005"), std::string("scene.orientation_noise=0"),
        "scene.average=" + average}) {
    ApplyScenarioOverride(&config, assignment);
  }
  SceneFeed feed(loop.model(), config, 42);
  control::KnowledgeBase knowledge =
      control::DefaultKnowledge(loop.model(), *loop.data(), cell.places().robots);
  const control::ActionRequest approach{control::ActionKind::kApproach, control::Target::kObject,
                                        0};
  const int body = cell.objects()[0].body;
  double squares = 0.0;
  int taken = 0, seen = 0;
  while (taken < samples) {
    EXPECT_TRUE(loop.Step());
    if (!feed.Poll(*loop.data()) || ++seen <= settle) continue;
    feed.Ground(approach, *loop.data(), &knowledge);
    squares += (knowledge.objects[0].position - Eigen::Vector3d(loop.data()->xpos + 3 * body))
                   .squaredNorm();
    ++taken;
  }
  return std::sqrt(squares / (3.0 * samples));
}

TEST(SceneAverageTest, APoseAtRestIsAveragedDownTowardsTheTargetPrecision) {
  // issue 20's depth camera: 5 mm per axis. No averaging: the knowledge base is 5 mm off.
  const double raw = GroundingSd("0", 0, 300);
  // (5 / 0.5)^2 = 100 samples wanted, 30 allowed by scene.average 0.25 s at 120 Hz:
  // 5 / sqrt(30) = 0.91 mm
  const double averaged = GroundingSd("0.25", 30, 300);
  // 1 s allows the 100: 0.5 mm
  const double longer = GroundingSd("1", 100, 300);
  std::printf("  grounding sd per axis at 5 mm: %.2f mm raw, %.2f mm (0.25 s), %.2f mm (1 s)\n",
              raw * 1e3, averaged * 1e3, longer * 1e3);
  EXPECT_NEAR(raw, 0.005, 0.0006);
  // consecutive windows share samples, so 300 groundings are fewer independent draws: loose
  EXPECT_NEAR(averaged, 0.005 / std::sqrt(30.0), 0.0004);
  EXPECT_NEAR(longer, 0.0005, 0.0003);
}

}  // namespace
}  // namespace conchrc::app
