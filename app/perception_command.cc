#include "app/perception_command.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <numeric>
#include <string>
#include <vector>

#include "app/cell_options.h"
#include "app/cli_checks.h"
#include "app/evaluation/inspection_evaluation.h"

namespace conchrc::app {
namespace {

namespace perception = conchrc::perception;

struct EvalOptions {
  CellOptions cell;
  int objects = 200;
  std::uint64_t seed = 1;
  bool verbose = false;
  InspectionEvaluationConfig config;
};

double Percentile(std::vector<double> values, double p) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const std::size_t i = std::min(values.size() - 1, static_cast<std::size_t>(p * values.size()));
  return values[i];
}

double Mean(const std::vector<double>& values) {
  return values.empty() ? 0.0 : std::accumulate(values.begin(), values.end(), 0.0) / values.size();
}

void PrintLatency(const char* what, const std::vector<double>& ms) {
  std::printf("%-28s mean %7.2f ms  median %7.2f ms  p90 %7.2f ms  max %7.2f ms\n", what, Mean(ms),
              Percentile(ms, 0.5), Percentile(ms, 0.9), Percentile(ms, 1.0));
}

void Run(const EvalOptions& options, perception::InspectionMode mode) {
  InspectionEvaluationConfig config = options.config;
  config.mode = mode;
  const twin::CellConfig cell = ResolveCellConfig(options.cell);
  const bool visual = mode == perception::InspectionMode::kVisual;
  const auto start = std::chrono::steady_clock::now();
  const InspectionEvaluation result = EvaluateInspection(
      cell, config, options.objects, options.seed, [&](const EvaluatedObject& object) {
        const bool wrong = object.result.label != object.truth;
        if (!options.verbose && !wrong) return;
        std::string kinds;
        for (const twin::SurfaceDefect& d : object.defects) {
          char buffer[48];
          std::snprintf(buffer, sizeof(buffer), " %s(%.2f)", twin::ToString(d.kind).c_str(),
                        d.severity);
          kinds += buffer;
        }
        std::printf("object %d: truth %s answer %s confidence %.2f views %d%s | %s\n", object.index,
                    perception::ToString(object.truth).c_str(),
                    perception::ToString(object.result.label).c_str(), object.result.confidence,
                    object.result.views_seen, kinds.c_str(), object.result.reason.c_str());
        for (const EvaluatedView& v : object.views) {
          std::printf("  view %d: tag %3.0f deg off, %s\n", v.index, v.tag_off_deg,
                      v.reason.c_str());
        }
        std::fflush(stdout);
      });
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  std::printf(
      "\n%s mode, %d objects (seed %llu), up to %d views each, %dx%d from %s at %.2f m,\n"
      "tilt <= %.2f rad, offset <= %.3f m",
      visual ? "visual" : "tag", options.objects, static_cast<unsigned long long>(options.seed),
      config.views, config.width, config.height, config.camera.c_str(), config.distance_m,
      config.max_tilt_rad, config.max_offset_m);
  if (visual) {
    std::printf(", defect probability %.2f, severity %.2f .. %.2f", config.defect_probability,
                config.min_severity, config.max_severity);
  }
  std::printf("\n\ntruth \\ answer   faulty  non_faulty      na\n");
  const char* names[] = {"faulty", "non_faulty", "na"};
  for (int t = 0; t < (visual ? 2 : 3); ++t) {
    std::printf("%-14s %8d  %10d  %6d\n", names[t], result.confusion[t][0], result.confusion[t][1],
                result.confusion[t][2]);
  }
  const int n = static_cast<int>(result.objects.size());
  int wrong_decided = 0;
  for (int t = 0; t < 3; ++t) {
    for (int a = 0; a < 2; ++a) wrong_decided += a != t ? result.confusion[t][a] : 0;
  }
  std::printf("\naccuracy %.3f (%d of %d); na rate %.3f; wrong decided answers %d\n",
              result.accuracy(), result.correct(), n, result.na_rate(), wrong_decided);
  for (const auto& [kind, counts] : result.by_kind) {
    std::printf("  %-6s on %3d faulty objects: detected %3d (%.2f)\n", twin::ToString(kind).c_str(),
                counts[0], counts[1], counts[0] ? static_cast<double>(counts[1]) / counts[0] : 0.0);
  }
  if (!visual) {
    // every view's outcome
    std::map<std::string, int> reasons;
    for (const EvaluatedObject& o : result.objects) {
      for (const EvaluatedView& v : o.views) {
        // a read by its method; a failure by its words, the numbers left out
        std::string key;
        for (const char c : v.label.empty() ? v.reason.substr(0, v.reason.find(" (")) : v.reason) {
          if (std::isdigit(static_cast<unsigned char>(c)) == 0) {
            key += c;
          } else if (key.empty() || key.back() != '#') {
            key += '#';
          }
        }
        ++reasons[key];
      }
    }
    std::printf("\nviews by outcome:\n");
    for (const auto& [reason, count] : reasons) std::printf("  %5d  %s\n", count, reason.c_str());
  }
  std::printf("\n%d views (%.2f per object); latency per view:\n", result.views,
              static_cast<double>(result.views) / std::max(1, n));
  PrintLatency("render (EGL, wall)", result.render_ms);
  PrintLatency(visual ? "classify (wall)" : "tag decode (wall)", result.classify_ms);
  PrintLatency(visual ? "classify (thread CPU)" : "tag decode (thread CPU)",
               result.classify_cpu_ms);
  std::printf("total %.1f s (includes cell compilation per batch of 32 objects)\n", seconds);
}

void AddEvalOptions(CLI::App* command, EvalOptions* options, bool visual) {
  AddCellOptions(command, &options->cell);
  // bounded: about 0.1-0.4 s of rendering and decoding each, so 10^5 objects are hours, and a
  // million only ended in bad_alloc (issue 20)
  command->add_option("--objects", options->objects, "objects to render and classify (1 to 100000)")
      ->check(CLI::Range(1, 100000));
  command->add_option("--seed", options->seed, "seed of the textures, labels and poses");
  command->add_option("--views", options->config.views, "views per object, 2 pi / views apart")
      ->check(CLI::Range(1, 36));
  command->add_option("--width", options->config.width, "view width [px]");
  command->add_option("--height", options->config.height, "view height [px]");
  command->add_option("--camera", options->config.camera, "camera to render");
  command->add_option("--distance", options->config.distance_m,
                      "inspection point along the camera axis [m]");
  command->add_option("--max-tilt", options->config.max_tilt_rad, "axis tilt bound [rad]");
  command->add_option("--max-offset", options->config.max_offset_m, "offset bound per axis [m]");
  command
      ->add_option("--min-confidence", options->config.inspector.min_confidence,
                   "confidence under which the answer is na")
      ->check(CLI::Range(0.0, 1.0));
  if (visual) {
    command
        ->add_option("--defect-probability", options->config.defect_probability,
                     "share of objects with defects")
        ->check(CLI::Range(0.0, 1.0));
    CLI::Option* min_severity =
        command
            ->add_option("--min-severity", options->config.min_severity,
                         "lowest defect contrast, (0, 1]; contrasts drawn up to 1")
            ->check(FiniteNumberIn(0.0, 1.0, /*low_open=*/true));
    command
        ->add_option_function<double>(
            "--severity",
            [options](double severity) {
              options->config.min_severity = severity;
              options->config.max_severity = severity;
            },
            "every defect of this one contrast, (0, 1] (detection against severity)")
        ->check(FiniteNumberIn(0.0, 1.0, /*low_open=*/true))
        ->excludes(min_severity);
    command
        ->add_option("--evidence-midpoint", options->config.inspector.visual.evidence_midpoint,
                     "blob area (normalised pixels) at defect probability 0.5")
        ->check(PositiveNumber());
    command
        ->add_option("--faint-fraction", options->config.inspector.visual.faint_fraction,
                     "faint evidence at this fraction of the defect thresholds, (0, 1)")
        ->check(FiniteNumberIn(0.0, 1.0, /*low_open=*/true, /*high_open=*/true));
  }
  command
      ->add_option("--presentation", options->config.presentation,
                   "scenario: as the right arm presents (axis across the image); upright: axis "
                   "along world z (the older evaluation)")
      ->transform(CLI::CheckedTransformer(
          std::map<std::string, Presentation>{{"scenario", Presentation::kScenario},
                                              {"upright", Presentation::kUpright}},
          CLI::ignore_case));
  command->add_option("--depth-band", options->config.depth_band_m,
                      "object mask: depth within this of the inspection distance [m]");
  command->add_flag("!--no-depth-mask", options->config.depth_mask,
                    "segment by wood colour instead of the depth band");
  command->add_flag("!--no-aspect", options->config.known_aspect,
                    "do not tell the inspector the objects' aspect (side views assumed)");
  command->add_option("--save-views", options->config.save_views_dir,
                      "write every view as PNG into this folder");
  command->add_flag("--verbose", options->verbose, "print every object, not only the wrong ones");
}

}  // namespace

void RegisterPerceptionCommand(CLI::App& app) {
  CLI::App* perception_command =
      app.add_subcommand("perception", "measure the perception layer on the twin's renders");
  perception_command->require_subcommand(1);
  auto visual = std::make_shared<EvalOptions>();
  CLI::App* eval_visual = perception_command->add_subcommand(
      "eval-visual", "visual defect mode: confusion matrix, accuracy, latency per view");
  AddEvalOptions(eval_visual, visual.get(), true);
  eval_visual->callback([visual] { Run(*visual, perception::InspectionMode::kVisual); });
  auto tags = std::make_shared<EvalOptions>();
  CLI::App* eval_tags = perception_command->add_subcommand(
      "eval-tags", "tag (QR) mode: confusion matrix, accuracy, latency per view");
  AddEvalOptions(eval_tags, tags.get(), false);
  eval_tags->callback([tags] { Run(*tags, perception::InspectionMode::kTag); });
}

}  // namespace conchrc::app
