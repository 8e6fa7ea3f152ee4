// Import (and export) of the text format of the public hierarchical AND/OR graph library that
// FlexHRC used, so existing models load unchanged.
//
// Format (one record per line; tokens separated by any white space; blank lines are ignored and a
// line whose first non-blank character is '#' is a comment, which the original crashes on):
//   NAME NODE_COUNT ROOT
//   NODE COST                             (NODE_COUNT lines)
//   ARC CHILD_COUNT PARENT COST LOWER     (per hyper-arc, then CHILD_COUNT lines: CHILD)
// LOWER is `-` or the name of a lower-layer graph file without `.txt`. Like the original it is
// resolved relative to the folder of the TOP-LEVEL file (even from a lower-layer file in a
// subfolder); when that file does not exist it is tried beside the including file. The older
// variant has no LOWER column (detected from the first hyper-arc header's token count). Children
// of a refined arc map to the lower graph's leaves by name, then in declaration order (see
// ArcSpec). Every mistake throws GraphError with the file and line.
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
