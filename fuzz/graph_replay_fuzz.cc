// Fuzz target: event lines as `conchrc graph dot --events` and `graph play` replay them
// (planning/events.h: ParseEvent, then Apply), on a shipped or test graph, checked against the
// engine's own exact definition after every line. Two engines replay the same lines, one with
// lazy costs (the default) and one with eager propagation; after each line both must have
// accepted or both rejected it, and both must hold exactly the costs recomputed from scratch,
// the same best arcs and the same remaining cost. A rejected line must change nothing. Any
// difference is a finding (abort), as is a crash or a sanitizer report.
//
// The first line may choose the graph: "# model: nested" (tests/data/planning/costs/Nested.txt,
// hierarchical, refined arcs two deep), "# model: hier" (tests/data/planning/hier/top.txt) or
// the default, models/graphs/inspection.yaml with 2 objects (concurrent graphs, entangled
// nodes, several agents). Seeds: fuzz/corpus/graph_replay (logs of solving runs).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "fuzz/fuzz_input.h"
#include "planning/engine.h"
#include "planning/events.h"
#include "planning/yaml_format.h"

namespace {

using conchrc::planning::Engine;
using conchrc::planning::EngineOptions;
using conchrc::planning::Model;
using conchrc::planning::NodeId;

std::shared_ptr<const Model> Load(const std::string& path, int objects) {
  return std::make_shared<const Model>(conchrc::planning::LoadModel(path, objects));
}

const std::shared_ptr<const Model>& ModelFor(std::string_view first_line) {
  static const std::shared_ptr<const Model> inspection =
      Load(CONCHRC_MODELS_DIR "/graphs/inspection.yaml", 2);
  static const std::shared_ptr<const Model> nested =
      Load(CONCHRC_TEST_DATA_DIR "/planning/costs/Nested.txt", 0);
  static const std::shared_ptr<const Model> hier =
      Load(CONCHRC_TEST_DATA_DIR "/planning/hier/top.txt", 0);
  if (first_line == "# model: nested") return nested;
  if (first_line == "# model: hier") return hier;
  return inspection;
}

[[noreturn]] void Finding(const Model& model, NodeId node, const char* what,
                          std::string_view line) {
  std::fprintf(stderr, "graph_replay: %s at node %s after line '%.*s'\n", what,
               node >= 0 ? model.QualifiedName(node).c_str() : "(model)",
               static_cast<int>(line.size()), line.data());
  std::abort();
}

// Both engines hold exactly the from-scratch costs and agree with each other.
void Check(const Engine& lazy, const Engine& eager, std::string_view line) {
  const Model& model = lazy.model();
  const std::vector<double> scratch = eager.CostsFromScratch();
  for (NodeId n = 0; n < static_cast<NodeId>(model.nodes().size()); ++n) {
    const double exact = scratch[static_cast<std::size_t>(n)];
    if (lazy.remaining_cost(n) != exact) Finding(model, n, "lazy cost differs from scratch", line);
    if (eager.remaining_cost(n) != exact) {
      Finding(model, n, "eager cost differs from scratch", line);
    }
    if (lazy.best_arc(n) != eager.best_arc(n)) Finding(model, n, "best arcs differ", line);
    if (lazy.met(n) != eager.met(n)) Finding(model, n, "met differs", line);
  }
  if (lazy.remaining_cost() != eager.remaining_cost()) {
    Finding(model, -1, "remaining costs differ", line);
  }
  if (lazy.solved() != eager.solved()) Finding(model, -1, "solved differs", line);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = conchrc::fuzz::AsText(data, size);
  const std::string_view all(text);
  const std::shared_ptr<const Model>& model = ModelFor(all.substr(0, all.find('\n')));
  Engine lazy(model, EngineOptions{false, true});
  Engine eager(model, EngineOptions{false, false});
  std::size_t begin = 0;
  while (begin <= all.size()) {
    const std::size_t end = std::min(all.find('\n', begin), all.size());
    const std::string_view line = all.substr(begin, end - begin);
    begin = end + 1;
    const double before = lazy.remaining_cost();
    const bool lazy_ok = conchrc::planning::ApplyLine(lazy, line).ok();
    const bool eager_ok = conchrc::planning::ApplyLine(eager, line).ok();
    if (lazy_ok != eager_ok) Finding(*model, -1, "one engine accepted, one rejected", line);
    if (!lazy_ok && lazy.remaining_cost() != before) {
      Finding(*model, -1, "a rejected line changed the cost", line);
    }
    Check(lazy, eager, line);
  }
  return 0;
}
