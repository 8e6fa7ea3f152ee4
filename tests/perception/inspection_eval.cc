// Evaluation of the visual defect mode on a generated set of wooden cylinders (not a test: it
// prints the confusion matrix and the misclassified objects). Usage:
//   inspection_eval [objects=200] [first_seed=1000] [views=6] [min_severity=0.6]
#include <cstdio>
#include <cstdlib>
#include <string>

#include "perception/defect_inspector.h"
#include "tests/include/visual_inspection_set.h"

int main(int argc, char** argv) {
  using namespace conchrc;
  const int objects = argc > 1 ? std::atoi(argv[1]) : 200;
  const std::uint64_t first = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 1000;
  testing::VisualSetOptions options;
  if (argc > 3) options.views = std::atoi(argv[3]);
  if (argc > 4) options.min_severity = std::atof(argv[4]);
  perception::DefectInspectorConfig config;
  config.mode = perception::InspectionMode::kVisual;
  config.max_views = options.views;
  perception::DefectInspector inspector(config);
  // rows: truth (faulty, non_faulty); columns: answer (faulty, non_faulty, na)
  int matrix[2][3] = {};
  for (int i = 0; i < objects; ++i) {
    const auto object = testing::MakeVisualObject(first + i, options);
    inspector.Reset();
    for (int k = 0; k < static_cast<int>(object.views.size()) && !inspector.Done(); ++k) {
      inspector.AddView(object.views[k], k);
    }
    const auto result = inspector.Result();
    const int truth = object.surface.faulty() ? 0 : 1;
    const int answer = static_cast<int>(result.label);
    ++matrix[truth][answer];
    const bool wrong = (truth == 0 && answer != 0) || (truth == 1 && answer != 1);
    if (wrong) {
      std::string kinds;
      for (const auto& d : object.surface.defects) {
        kinds += twin::ToString(d.kind) + "(" + std::to_string(d.severity).substr(0, 4) + ") ";
      }
      std::printf("seed %llu truth %s answer %s conf %.2f %s| %s\n",
                  static_cast<unsigned long long>(object.seed),
                  truth == 0 ? "faulty" : "non_faulty", perception::ToString(result.label).c_str(),
                  result.confidence, kinds.c_str(), result.reason.c_str());
    }
  }
  const int decided = matrix[0][0] + matrix[0][1] + matrix[1][0] + matrix[1][1];
  std::printf("\n%d objects, %d views each, defect severity >= %.2f (seeds %llu..%llu)\n", objects,
              options.views, options.min_severity, static_cast<unsigned long long>(first),
              static_cast<unsigned long long>(first + objects - 1));
  std::printf("truth \\ answer   faulty  non_faulty  na\n");
  std::printf("faulty          %6d  %10d  %3d\n", matrix[0][0], matrix[0][1], matrix[0][2]);
  std::printf("non_faulty      %6d  %10d  %3d\n", matrix[1][0], matrix[1][1], matrix[1][2]);
  std::printf("accuracy over all objects: %.3f; over decided (not na): %.3f; na rate %.3f\n",
              static_cast<double>(matrix[0][0] + matrix[1][1]) / objects,
              decided > 0 ? static_cast<double>(matrix[0][0] + matrix[1][1]) / decided : 0.0,
              static_cast<double>(matrix[0][2] + matrix[1][2]) / objects);
  return 0;
}
