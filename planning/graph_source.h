// Reading a graph file from disk, for both formats (text_format, yaml_format): every way a path
// can fail to be a readable graph file becomes a GraphError naming it, and the text is
// normalised the way editors write it.
#ifndef CONCHRC_PLANNING_GRAPH_SOURCE_H_
#define CONCHRC_PLANNING_GRAPH_SOURCE_H_

#include <cstddef>
#include <string>

#include "planning/model.h"

namespace conchrc::planning {

// Files above this size are refused before reading: the largest graph the engine is measured on
// (10^6 nodes in the text format) is about 60 MB.
inline constexpr std::size_t kMaxGraphFileBytes = std::size_t{256} << 20;

// The bytes of the graph file at `path`. Throws GraphError at `from` (the file or line that named
// it) when the path does not exist, is a symlink loop, a folder or another non-regular file, is
// larger than kMaxGraphFileBytes, or cannot be read.
std::string ReadGraphSource(const std::string& path, const SourceLocation& from);

// `text` without a leading UTF-8 byte-order mark, with CR LF and lone CR line ends turned into LF
// (files saved on Windows, or by classic Mac editors, read like any other).
std::string NormaliseGraphText(std::string text);

// Whether `path` names a regular file, following symlinks; false (never a throw) for a missing
// path, a symlink loop, a folder or a path the process may not inspect.
bool IsRegularGraphFile(const std::string& path);

}  // namespace conchrc::planning

#endif  // CONCHRC_PLANNING_GRAPH_SOURCE_H_
