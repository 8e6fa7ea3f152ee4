// Checks of a ModelSpec on names, before anything is built (planning/model_builder.cc): the
// per-graph rules (unique node and arc names, arcs between known nodes, one root or the declared
// one, no cycles) and the lookups the builder shares with them. Internal to planning/: the
// public entry point is BuildModel (planning/model.h), which throws GraphError.
#ifndef CONCHRC_PLANNING_SPEC_VALIDATION_H_
#define CONCHRC_PLANNING_SPEC_VALIDATION_H_

#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "planning/model.h"
#include "planning/name_index.h"
#include "planning/scratch_arena.h"

namespace conchrc::planning::internal {

// "FILE:LINE" ("<graph>" for a spec built in code; no line when it is 0).
std::string Where(const SourceLocation& where);

// Throws GraphError at `where` unless `name` is non-empty and has no '/', '"' or line break.
void CheckName(const std::string& name, const char* what, const SourceLocation& where);

// Throws GraphError at `where` unless `cost` is exactly representable (cost_units.h: ExactUnits),
// naming the element ("node 'a': cost ...", with the agent for a per-agent action cost).
void CheckCost(double cost, const char* kind, const std::string& name, const SourceLocation& where,
               const std::string& agent = {});

// Graph specs by name (the first of each name; duplicates are rejected by the builder).
using SpecIndex = std::unordered_map<std::string_view, const GraphSpec*>;
SpecIndex IndexSpecs(const ModelSpec& spec);
const GraphSpec* FindSpec(const SpecIndex& index, const std::string& name);

// A graph spec's hyper-arcs by node index (so instantiating a spec, possibly many times, needs no
// name lookups): arc a's parent and its children children[child_begin[a] .. child_begin[a + 1]).
// `nodes` and `arcs` are the validation's name indices (name -> position in graph.nodes,
// graph.arcs; their key is that element's name): the model takes them over for an instance whose
// names are the spec's (Model::IndexNames), so the names are hashed and probed once per load, not
// twice. ValidateModelSpec keeps them for the graph with the most nodes (and the one with the most
// arcs) only, and empties the others. The three arrays are in the validation's scratch arena.
struct ResolvedArcs {
  ScratchVector<int> parent;
  ScratchVector<int> child_begin;
  ScratchVector<int> children;
  NameIndex nodes;
  NameIndex arcs;
  std::size_t actions = 0;  // the graph's actions, over all its hyper-arcs
};

// Bytes for the validation's and Model::Link's temporary arrays, about their most at once (a first
// block of a ScratchArena that is too big costs nothing: untouched pages are not faulted in).
std::size_t ScratchBytes(const ModelSpec& spec);

// Per-graph validation on names; returns the index of the root node. Warnings go to *warnings;
// the arcs by node index and the name indices to *resolved (its arrays in *scratch, which must
// outlive them); the check's own temporary arrays are given back to *scratch. Throws GraphError.
int ValidateGraphSpec(const ModelSpec& model, const SpecIndex& specs, const GraphSpec& graph,
                      std::vector<std::string>* warnings, ResolvedArcs* resolved,
                      ScratchArena* scratch);

}  // namespace conchrc::planning::internal

#endif  // CONCHRC_PLANNING_SPEC_VALIDATION_H_
