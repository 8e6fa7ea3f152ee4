#include "app/graph_command.h"

#include <algorithm>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "perception/output_file.h"
#include "planning/dot.h"
#include "planning/engine.h"
#include "planning/events.h"
#include "planning/model.h"
#include "planning/traversal.h"
#include "planning/yaml_format.h"

namespace conchrc::app {

namespace {

namespace planning = conchrc::planning;

struct GraphOptions {
  std::vector<std::string> files;
  std::string events;
  std::string output;
  int objects = 0;
  bool meet_parent = false;
  bool strict = false;
};

std::string Cost(double cost) {
  if (cost == planning::kInfinity) return "inf (no cooperation path remains)";
  std::ostringstream out;
  out << cost;
  return out.str();
}

void PrintSummary(const std::string& file, const planning::Engine& engine, std::ostream& out) {
  const planning::Model& m = engine.model();
  int layers = 0, leaves = 0;
  for (const planning::Graph& graph : m.graphs()) {
    layers = std::max(layers, graph.depth + 1);
    leaves += static_cast<int>(graph.leaves.size());
  }
  bool refined = false;
  for (const planning::Arc& arc : m.arcs()) refined = refined || arc.lower != planning::kNone;
  out << file << ": model '" << m.name() << "'\n";
  for (const std::string& warning : m.warnings()) out << "  warning: " << warning << '\n';
  if (refined) {
    out << "  refined hyper-arcs cost: " << planning::ToString(m.refined_arc_cost())
        << (m.refined_arc_cost() == planning::RefinedArcCost::kSubstitute
                ? " (the lower graph's cost replaces the arc's own)\n"
                : " (the arc's own cost plus the lower graph's)\n");
  }
  out << "  graph instances: " << m.graphs().size() << " (concurrent " << m.concurrent().size()
      << ", layers " << layers << ", objects " << m.objects() << ")\n"
      << "  nodes: " << m.nodes().size() << ", hyper-arcs: " << m.arcs().size()
      << ", actions: " << m.actions().size() << ", leaves: " << leaves
      << ", agents: " << m.agents().size() << '\n';
  for (planning::GraphId g = 0; g < static_cast<planning::GraphId>(m.graphs().size()); ++g) {
    const planning::Graph& graph = m.graph(g);
    if (graph.role == planning::GraphRole::kLower && m.graphs().size() > 12) continue;
    out << "  "
        << (graph.role == planning::GraphRole::kTermination ? "termination "
            : graph.role == planning::GraphRole::kLower     ? "lower "
                                                            : "graph ")
        << graph.name << ": root '" << m.node(graph.root).name << "', "
        << (graph.end_node - graph.first_node) << " nodes, " << (graph.end_arc - graph.first_arc)
        << " hyper-arcs, cheapest cost " << Cost(engine.remaining_cost(graph.root)) << '\n';
  }
  out << "  cheapest cost to the root: " << Cost(engine.remaining_cost()) << '\n';
}

void PrintSuggestions(const planning::Engine& engine, std::ostream& out) {
  if (engine.solved()) {
    out << "  solved: root '"
        << engine.model().QualifiedName(engine.model().graph(engine.model().top()).root)
        << "' is met\n";
    return;
  }
  if (engine.failed()) {
    out << "  failed: no feasible node or hyper-arc remains\n";
    return;
  }
  out << "  cost to the root: " << Cost(engine.remaining_cost()) << '\n';
  for (const planning::Step& step : planning::Suggest(engine))
    out << "  suggest " << planning::Describe(engine.model(), step) << '\n';
}

// Loads a model and reports its warnings (nodes that cannot contribute, ...) on stderr.
std::shared_ptr<const planning::Model> Load(const std::string& file, int objects) {
  auto model = std::make_shared<const planning::Model>(planning::LoadModel(file, objects));
  for (const std::string& warning : model->warnings())
    std::cerr << "conchrc: warning: " << warning << '\n';
  return model;
}

void RunCheck(const GraphOptions& options) {
  int bad = 0;
  for (const std::string& file : options.files) {
    try {
      const planning::Engine engine(Load(file, options.objects));
      PrintSummary(file, engine, std::cout);
    } catch (const std::invalid_argument& error) {
      std::cerr << "conchrc: " << error.what() << '\n';
      ++bad;
    }
  }
  if (bad > 0) {
    throw std::invalid_argument(std::to_string(bad) + " of " +
                                std::to_string(options.files.size()) + " graph files are invalid");
  }
}

void ReplayLog(planning::Engine& engine, const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("cannot open event log '" + path + "'");
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    const planning::EventResult result = planning::ApplyLine(engine, line);
    if (!result.ok()) {
      throw std::invalid_argument(path + ":" + std::to_string(number) + ": event rejected (" +
                                  planning::ToString(result.status) + "): " + result.message);
    }
  }
}

void RunDot(const GraphOptions& options) {
  planning::Engine engine(Load(options.files.front(), options.objects),
                          planning::EngineOptions{options.meet_parent});
  if (!options.events.empty()) ReplayLog(engine, options.events);
  const std::string dot = planning::ToDot(engine);
  if (options.output.empty()) {
    std::cout << dot;
  } else {
    // all or nothing, every write checked (a full disk left a 0-byte file); exit 2 naming it
    perception::WriteFileAtomically(options.output, dot);
  }
}

void RunPlay(const GraphOptions& options) {
  planning::Engine engine(Load(options.files.front(), options.objects),
                          planning::EngineOptions{options.meet_parent});
  std::cout << "start\n";
  PrintSuggestions(engine, std::cout);
  std::string line;
  int rejected = 0;
  for (int number = 1; std::getline(std::cin, line); ++number) {
    planning::EventResult error;
    const std::optional<planning::Event> event = planning::ParseEvent(line, &error);
    if (!event && error.ok()) continue;  // blank or comment
    const planning::EventResult result = event ? planning::Apply(engine, *event) : error;
    if (result.ok()) {
      std::cout << "accepted " << planning::FormatEvent(*event) << '\n';
      PrintSuggestions(engine, std::cout);
    } else {
      ++rejected;
      std::cout << "rejected line " << number << " (" << planning::ToString(result.status)
                << "): " << result.message << '\n';
    }
  }
  std::cout << "end: "
            << (engine.solved()   ? "solved"
                : engine.failed() ? "failed"
                                  : "in progress")
            << ", " << rejected << " rejected\n";
  if (options.strict && rejected > 0) {
    throw std::invalid_argument(std::to_string(rejected) + " events were rejected");
  }
}

}  // namespace

void RegisterGraphCommand(CLI::App& app) {
  auto options = std::make_shared<GraphOptions>();
  CLI::App* graph = app.add_subcommand("graph",
                                       "Validate, draw and play AND/OR graph models "
                                       "(.txt: original text format, .yaml: project's)");
  graph->require_subcommand(1);

  CLI::App* check = graph->add_subcommand(
      "check",
      "Validate graph files and print a summary with the cheapest cost to each root.\n"
      "Text format (.txt, the original library's): the header's declared root is taken; nodes\n"
      "that cannot contribute to it are named in a warning (stderr and the summary). Lower-layer\n"
      "graphs are resolved by file path (the same graph name may appear in two folders).\n"
      "Costs of a hyper-arc refined by a lower graph: 'substitute' (the text format, and the\n"
      "YAML default) counts the lower graph's cost (its root, internal nodes, arcs and own\n"
      "leaves) in place of the arc's own cost, as the original library does; 'additive' (YAML\n"
      "key `refined_arc_cost: additive`) counts the arc's cost plus the lower graph's, a mapped\n"
      "lower leaf carrying its upper child's cost. See planning/engine.h.");
  check->add_option("files", options->files, "graph files")->required();
  check->add_option("--objects", options->objects, "instances of per-object graphs")
      ->check(CLI::PositiveNumber);
  check->callback([options] { RunCheck(*options); });

  CLI::App* dot = graph->add_subcommand("dot", "Write Graphviz DOT (with state after --events)");
  dot->add_option("file", options->files, "graph file")->required()->expected(1);
  dot->add_option("--events", options->events, "event log to replay first (one event per line)");
  dot->add_option("-o,--output", options->output, "output file (default: standard output)");
  dot->add_option("--objects", options->objects, "instances of per-object graphs")
      ->check(CLI::PositiveNumber);
  dot->add_flag("--meet-parent", options->meet_parent, "meet an arc's parent when it is solved");
  dot->callback([options] { RunDot(*options); });

  CLI::App* play = graph->add_subcommand(
      "play",
      "Read events from standard input (met NODE | solved ARC | done ARC ACTION [AGENT]) "
      "and print the suggestions after each");
  play->add_option("file", options->files, "graph file")->required()->expected(1);
  play->add_option("--objects", options->objects, "instances of per-object graphs")
      ->check(CLI::PositiveNumber);
  play->add_flag("--meet-parent", options->meet_parent, "meet an arc's parent when it is solved");
  play->add_flag("--strict", options->strict, "exit with code 2 if any event was rejected");
  play->callback([options] { RunPlay(*options); });
}

}  // namespace conchrc::app
