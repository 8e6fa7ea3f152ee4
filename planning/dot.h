// Graphviz DOT export of a model and, optionally, its state.
#ifndef CONCHRC_PLANNING_DOT_H_
#define CONCHRC_PLANNING_DOT_H_

#include <string>

#include "planning/engine.h"

namespace conchrc::planning {

// One cluster per graph instance. Nodes are ellipses (green filled: met; yellow: feasible; the
// root doubled); hyper-arcs are small boxes with edges from each child and to the parent (green:
// solved; orange: feasible; grey dashed: made unfeasible); the cheapest derivation's arcs are
// drawn bold. Red dashed edges join entangled nodes to their sources, dotted blue edges join a
// refined arc to the root of its lower graph and a mapped child to its lower leaf.
std::string ToDot(const Engine& engine);

}  // namespace conchrc::planning

#endif  // CONCHRC_PLANNING_DOT_H_
