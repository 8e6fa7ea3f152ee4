// Import (and export) of the text format of the public hierarchical AND/OR graph library that
// FlexHRC used, so existing models load unchanged.
//
// Format (one record per line; tokens separated by any white space; blank lines are ignored and a
// line whose first non-blank character is '#' is a comment, which the original crashes on):
//   NAME NODE_COUNT ROOT
//   NODE COST                             (NODE_COUNT lines)
//   ARC CHILD_COUNT PARENT COST LOWER     (per hyper-arc, then CHILD_COUNT lines: CHILD)
// LOWER is `-` or the path of a lower-layer graph file without `.txt` (e.g. `BaseCabinet/Plate`).
// Like the original it is resolved relative to the folder of the TOP-LEVEL file (even from a
// lower-layer file in a subfolder); when that file does not exist it is tried beside the including
// file. Lower graphs are identified by their file, not their name: two files in different folders
// may declare the same graph name (the one loaded later is named `NAME@FOLDER` in the model, FOLDER
// relative to the top-level file with '/' written ':'). Names stay unique per file: a duplicate
// node or hyper-arc within one file is an error. Nested files are walked with an explicit stack
// (no recursion), so chains thousands of files deep load.
// ROOT: the declared root is taken, as the original does, even when other nodes are no hyper-arc's
// child; those nodes, and the nodes only they need, cannot contribute to the root and are named in
// a warning (Model::warnings(); `conchrc graph check` prints it on stderr and in its summary).
// Costs: a hyper-arc refined by a lower graph costs that graph's cheapest cost (its root, internal
// nodes, arcs and its own leaves) IN PLACE OF the arc's own COST, the original's rule
// (RefinedArcCost::kSubstitute, model.h and engine.h); the arc's children count in the upper
// graph. The older variant has no LOWER column (detected from the first hyper-arc header's token
// count). Children of a refined arc map to the lower graph's leaves by name, then in declaration
// order (see ArcSpec). COST values are decimals with at most 6 fractional digits and magnitude at
// most 1e9 (costs are exact integers of 1e-6, cost_units.h); others are refused with file:line.
// Every mistake throws GraphError with the file and line.
#ifndef CONCHRC_PLANNING_TEXT_FORMAT_H_
#define CONCHRC_PLANNING_TEXT_FORMAT_H_

#include <string>

#include "planning/model.h"

namespace conchrc::planning {

// Loads a top-level text file and, recursively, its lower-layer files.
ModelSpec LoadTextSpec(const std::string& path);

// Parses one graph from text (no lower layers may be referenced). `file` names it in errors.
GraphSpec ParseTextGraph(const std::string& text, const std::string& file);

// Writes one graph (no actions, processes or entanglements: the format cannot say them).
std::string ToTextFormat(const GraphSpec& graph);

}  // namespace conchrc::planning

#endif  // CONCHRC_PLANNING_TEXT_FORMAT_H_
