#include "planning/text_format.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <system_error>
#include <vector>

#include "planning/graph_source.h"

namespace conchrc::planning {

namespace {

struct Line {
  int number = 0;
  std::vector<std::string> tokens;
};

std::vector<Line> Tokenise(const std::string& text) {
  std::vector<Line> lines;
  std::istringstream in(text);
  std::string raw;
  int number = 0;
  while (std::getline(in, raw)) {
    ++number;
    std::istringstream words(raw);
    Line line{number, {}};
    std::string word;
    while (words >> word) line.tokens.push_back(word);
    if (line.tokens.empty() || line.tokens.front().front() == '#') continue;
    lines.push_back(std::move(line));
  }
  return lines;
}

bool IsNumber(const std::string& token, double* value) {
  errno = 0;
  char* end = nullptr;
  const double parsed = std::strtod(token.c_str(), &end);
  if (end == token.c_str() || *end != '\0' || errno != 0 || !std::isfinite(parsed)) return false;
  if (value != nullptr) *value = parsed;
  return true;
}

bool IsCount(const std::string& token, int* value) {
  if (token.empty() || token.size() > 9) return false;
  for (char c : token)
    if (c < '0' || c > '9') return false;
  *value = std::stoi(token);
  return true;
}

struct Parsed {
  GraphSpec graph;
  std::vector<std::pair<std::size_t, std::string>> lower;  // (arc index, LOWER token)
  std::vector<int> lower_lines;
};

// Parses with or without the LOWER column. Throws GraphError.
Parsed Parse(const std::vector<Line>& lines, const std::string& file, bool with_lower) {
  auto at = [&](int line) { return SourceLocation{file, line}; };
  Parsed parsed;
  GraphSpec& graph = parsed.graph;
  graph.where = at(1);
  if (lines.empty()) throw GraphError(at(1), "empty graph file (expected 'NAME NODE_COUNT ROOT')");
  const Line& header = lines.front();
  int node_count = 0;
  if (header.tokens.size() != 3 || !IsCount(header.tokens[1], &node_count)) {
    throw GraphError(at(header.number),
                     "expected 'NAME NODE_COUNT ROOT' (NODE_COUNT a non-negative integer)");
  }
  graph.name = header.tokens[0];
  graph.root = header.tokens[2];
  graph.where = at(header.number);
  graph.root_where = at(header.number);
  graph.declared_root_wins = true;  // the original takes the declared root (see model.h)
  std::size_t i = 1;
  for (int k = 0; k < node_count; ++k, ++i) {
    if (i >= lines.size()) {
      throw GraphError(at(lines.back().number), "NODE_COUNT is " + std::to_string(node_count) +
                                                    " but the file ends after " +
                                                    std::to_string(k) + " node lines");
    }
    const Line& line = lines[i];
    double cost = 0;
    if (line.tokens.size() != 2 || !IsNumber(line.tokens[1], &cost)) {
      throw GraphError(at(line.number), "NODE_COUNT is " + std::to_string(node_count) +
                                            " but line " + std::to_string(line.number) +
                                            " is not a 'NODE COST' line (node " +
                                            std::to_string(k + 1) + ")");
    }
    graph.nodes.push_back(
        NodeSpec{line.tokens[0], cost, {}, {}, {}, InstanceRef::kSame, false, at(line.number)});
  }
  if (i < lines.size() && lines[i].tokens.size() == 2 && IsNumber(lines[i].tokens[1], nullptr)) {
    throw GraphError(at(lines[i].number), "NODE_COUNT is " + std::to_string(node_count) +
                                              " but more 'NODE COST' lines follow");
  }
  const std::size_t header_size = with_lower ? 5 : 4;
  while (i < lines.size()) {
    const Line& line = lines[i++];
    int child_count = 0;
    double cost = 0;
    if (line.tokens.size() != header_size || !IsCount(line.tokens[1], &child_count) ||
        !IsNumber(line.tokens[3], &cost)) {
      throw GraphError(at(line.number),
                       std::string("expected a hyper-arc header 'ARC CHILD_COUNT PARENT COST") +
                           (with_lower ? " LOWER'" : "'"));
    }
    ArcSpec arc;
    arc.name = line.tokens[0];
    arc.parent = line.tokens[2];
    arc.cost = cost;
    arc.where = at(line.number);
    if (with_lower && line.tokens[4] != "-") {
      parsed.lower.emplace_back(graph.arcs.size(), line.tokens[4]);
      parsed.lower_lines.push_back(line.number);
    }
    for (int k = 0; k < child_count; ++k, ++i) {
      if (i >= lines.size()) {
        throw GraphError(at(line.number), "hyper-arc '" + arc.name + "': CHILD_COUNT is " +
                                              std::to_string(child_count) +
                                              " but the file ends after " + std::to_string(k) +
                                              " children");
      }
      if (lines[i].tokens.size() != 1) {
        throw GraphError(at(lines[i].number), "hyper-arc '" + arc.name + "': CHILD_COUNT is " +
                                                  std::to_string(child_count) + " but line " +
                                                  std::to_string(lines[i].number) +
                                                  " is not a child name (child " +
                                                  std::to_string(k + 1) + ")");
      }
      arc.children.push_back(lines[i].tokens[0]);
      arc.child_where.push_back(at(lines[i].number));
    }
    if (i < lines.size() && lines[i].tokens.size() == 1) {
      throw GraphError(at(lines[i].number), "hyper-arc '" + arc.name + "': CHILD_COUNT is " +
                                                std::to_string(child_count) +
                                                " but more child lines follow");
    }
    graph.arcs.push_back(std::move(arc));
  }
  return parsed;
}

Parsed ParseEitherVariant(const std::string& text, const std::string& file) {
  const std::vector<Line> lines = Tokenise(text);
  // The first hyper-arc header tells the variant: 5 tokens with LOWER, 4 without.
  int first_header_tokens = 0;
  if (!lines.empty()) {
    int node_count = 0;
    if (lines.front().tokens.size() == 3 && IsCount(lines.front().tokens[1], &node_count) &&
        static_cast<std::size_t>(node_count) + 1 < lines.size()) {
      first_header_tokens =
          static_cast<int>(lines[static_cast<std::size_t>(node_count) + 1].tokens.size());
    }
  }
  if (first_header_tokens == 4) return Parse(lines, file, false);
  return Parse(lines, file, true);
}

// The file's canonical path, the key that tells two spellings of one file apart; the path as
// given when it cannot be resolved (the file was read a moment ago: a race, not a user error).
std::string Canonical(const std::string& file) {
  std::error_code error;
  const std::filesystem::path canonical = std::filesystem::weakly_canonical(file, error);
  return error ? file : canonical.string();
}

}  // namespace

GraphSpec ParseTextGraph(const std::string& text, const std::string& file) {
  Parsed parsed = ParseEitherVariant(NormaliseGraphText(text), file);
  if (!parsed.lower.empty()) {
    throw GraphError(SourceLocation{file, parsed.lower_lines.front()},
                     "lower-layer graph '" + parsed.lower.front().second +
                         "' referenced from text without a file");
  }
  return std::move(parsed.graph);
}

ModelSpec LoadTextSpec(const std::string& path) {
  namespace fs = std::filesystem;
  ModelSpec spec;
  spec.where = SourceLocation{path, 0};
  spec.refined_arc_cost = RefinedArcCost::kSubstitute;  // the original library's reading
  const fs::path top_dir = fs::path(path).parent_path();
  struct Loaded {
    std::string spec_name;  // unique in the model
    std::string declared;   // the name on the file's header line
  };
  std::map<std::string, Loaded> loaded;           // canonical path -> names
  std::set<std::string> in_progress;              // canonical paths on the stack
  std::map<std::string, std::string> graph_file;  // spec name -> file
  // A depth-first walk over the lower-layer files with an explicit stack (a chain of thousands of
  // nested files must not overflow the call stack); graphs are appended after their lower graphs.
  struct Frame {
    std::string file, key;
    Parsed parsed;
    std::size_t next = 0;  // next entry of parsed.lower to resolve
  };
  std::vector<Frame> stack;
  auto open_file = [&](const std::string& file, const SourceLocation& from) {
    // read first: a path that is no readable file is refused naming it, before canonicalising
    const std::string text = NormaliseGraphText(ReadGraphSource(file, from));
    const std::string key = Canonical(file);
    Frame frame;
    frame.file = file;
    frame.key = key;
    frame.parsed = ParseEitherVariant(text, file);
    in_progress.insert(key);
    stack.push_back(std::move(frame));
  };
  open_file(path, SourceLocation{path, 0});
  std::string top_name;
  while (!stack.empty()) {
    Frame& frame = stack.back();
    if (frame.next < frame.parsed.lower.size()) {
      const auto& [arc_index, lower] = frame.parsed.lower[frame.next];
      const SourceLocation where{frame.file, frame.parsed.lower_lines[frame.next]};
      // like the original: relative to the top-level file's folder; then beside this file
      const fs::path first = top_dir / (lower + ".txt");
      const fs::path second = fs::path(frame.file).parent_path() / (lower + ".txt");
      fs::path chosen;
      if (IsRegularGraphFile(first.string())) {
        chosen = first;
      } else if (IsRegularGraphFile(second.string())) {
        chosen = second;
      } else {
        throw GraphError(where, "lower-layer file '" + lower + ".txt' not found (tried '" +
                                    first.string() + "' and '" + second.string() + "')");
      }
      const std::string key = Canonical(chosen.string());
      const auto done = loaded.find(key);
      if (done == loaded.end()) {
        if (in_progress.contains(key)) {
          throw GraphError(where,
                           "cycle of lower layers: '" + chosen.string() + "' includes itself");
        }
        open_file(chosen.string(), where);  // invalidates `frame`; this entry is resolved on return
        continue;
      }
      frame.parsed.graph.arcs[arc_index].lower = done->second.spec_name;
      ++frame.next;
      continue;
    }
    // Every lower graph is resolved: name this graph uniquely in the model (lower graphs are
    // resolved by file path, so two folders may each hold a graph of the same declared name).
    GraphSpec& graph = frame.parsed.graph;
    const std::string declared = graph.name;
    if (graph_file.contains(graph.name)) {
      std::string folder =
          fs::path(frame.file).parent_path().lexically_relative(top_dir).generic_string();
      std::replace(folder.begin(), folder.end(), '/', ':');
      if (folder.empty() || folder == ".") folder = "top";
      graph.name = declared + "@" + folder;
      for (int suffix = 2; graph_file.contains(graph.name); ++suffix)
        graph.name = declared + "@" + folder + "~" + std::to_string(suffix);
    }
    graph_file[graph.name] = frame.file;
    loaded[frame.key] = Loaded{graph.name, declared};
    in_progress.erase(frame.key);
    top_name = graph.name;
    spec.graphs.push_back(std::move(graph));
    stack.pop_back();
  }
  spec.name = top_name;
  // The top-level graph comes first (lower graphs were appended while it was being loaded).
  std::rotate(spec.graphs.rbegin(), spec.graphs.rbegin() + 1, spec.graphs.rend());
  return spec;
}

std::string ToTextFormat(const GraphSpec& graph) {
  std::ostringstream out;
  out.precision(17);
  std::string root = graph.root;
  out << graph.name << ' ' << graph.nodes.size() << ' ' << root << '\n';
  for (const NodeSpec& node : graph.nodes) out << node.name << ' ' << node.cost << '\n';
  for (const ArcSpec& arc : graph.arcs) {
    out << arc.name << ' ' << arc.children.size() << ' ' << arc.parent << ' ' << arc.cost << ' '
        << (arc.lower.empty() ? "-" : arc.lower) << '\n';
    for (const std::string& child : arc.children) out << child << '\n';
  }
  return out.str();
}

}  // namespace conchrc::planning
