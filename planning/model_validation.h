// Checks of a ModelSpec across its graphs, before anything is built (planning/model_builder.cc):
// unique agent and graph names, the termination graph, every graph on its own (spec_validation.h),
// no cycle of lower layers, the lower mappings (M1, M2) and the entanglement targets. Internal to
// planning/: BuildModel (model.h) is the entry point; everything throws GraphError.
#ifndef CONCHRC_PLANNING_MODEL_VALIDATION_H_
#define CONCHRC_PLANNING_MODEL_VALIDATION_H_

#include <string>
#include <unordered_map>
#include <vector>

#include "planning/model.h"
#include "planning/spec_validation.h"

namespace conchrc::planning::internal {

struct ValidatedSpecs {
  std::unordered_map<std::string, int> roots;  // per graph spec name: its root's node index
  std::unordered_map<const GraphSpec*, ResolvedArcs> resolved;  // per graph spec
};

// Warnings (the declared roots taken, planning/spec_validation.h) are appended to *warnings. The
// resolved arcs' arrays are in *scratch, which must outlive them.
ValidatedSpecs ValidateModelSpec(const ModelSpec& spec, const SpecIndex& specs,
                                 std::vector<std::string>* warnings, ScratchArena* scratch);

}  // namespace conchrc::planning::internal

#endif  // CONCHRC_PLANNING_MODEL_VALIDATION_H_
