// Synthetic graphs for tests and benchmarks. Deterministic: the same arguments give the same spec.
#ifndef CONCHRC_PLANNING_GENERATOR_H_
#define CONCHRC_PLANNING_GENERATOR_H_

#include <cstdint>

#include "planning/model.h"

namespace conchrc::planning {

// The original library's flat n-leg table assembly (its path count grows as 4^n): nodes
// Plate_initPose, Plate_assemblyPose, Table_FinalPose and per leg i Leg<i>_T, Leg<i>_middlePose,
// Leg<i>_Plate_connected (3 + 3n nodes, cost 0); hyper-arcs Plate_initPose -> Plate_assemblyPose
// (1); per leg, with P the previous stage (Plate_assemblyPose for leg 1, else
// Leg<i-1>_Plate_connected): {Leg<i>_T, P} -> Leg<i>_middlePose (2), {Leg<i>_T, P} ->
// Leg<i>_Plate_connected (1), {Leg<i>_middlePose} -> Leg<i>_Plate_connected (1), human
// alternatives {Leg<i>_middlePose} -> Leg<i>_Plate_connected (2) and {Leg<i>_T, P} ->
// Leg<i>_Plate_connected (5); and Leg<n>_Plate_connected -> Table_FinalPose (1): 2 + 5n arcs.
// Cheapest cost from the start: n + 2. legs >= 1.
GraphSpec TableAssemblyGraph(int legs);
ModelSpec TableAssembly(int legs);

// A wide 2-layer hierarchy: `width` work items s<i> -> t<i>, each refined by its own instance of
// a 3-node lower graph with two alternatives, joined to the root by a binary tree of AND arcs.
// About 6 * width nodes in all. width >= 1.
ModelSpec WideHierarchy(int width);

// A deep hierarchy: `depth` nested layers, each a chain of `chain` nodes whose middle arc is
// refined by the next layer, with a costlier unrefined alternative beside each refined arc.
// About depth * (chain + 1) nodes. depth >= 1, chain >= 3.
ModelSpec DeepHierarchy(int depth, int chain);

struct RandomGraphOptions {
  int nodes = 8;                   // >= 2
  int max_arcs_per_node = 3;       // OR alternatives into each non-leaf node
  int max_children = 3;            // AND children per arc
  int window = 0;                  // children drawn from the `window` previous nodes (0 = all)
  int max_cost = 4;                // integer costs in [0, max_cost] for nodes and arcs
  int max_actions = 0;             // actions per arc in [0, max_actions], each with a cost
  double lower_probability = 0.0;  // chance that a one-child arc is refined by a random lower graph
  int lower_nodes = 4;
  // Bounded sharing: a node is a child of arcs into at most this many distinct parents (0 = any
  // number). With 1, the OR alternatives of one parent may share children but no node is needed
  // twice by one derivation, so every remaining cost stays below the sum of all costs (with AND-
  // sharing the per-use costs of engine.h grow geometrically with the depth). A node whose window
  // has no free node left gets no arc (it becomes a leaf); the root always gets one.
  int max_parents = 0;
};

// A random single top-level graph (possibly with random lower graphs): leaves first, every node
// a child of some arc into a later node, the last node the root; AND-sharing happens freely.
ModelSpec RandomModel(const RandomGraphOptions& options, std::uint64_t seed);

}  // namespace conchrc::planning

#endif  // CONCHRC_PLANNING_GENERATOR_H_
