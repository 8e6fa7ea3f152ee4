#include "planning/graph_source.h"

#include <cerrno>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

namespace conchrc::planning {

std::string ReadGraphSource(const std::string& path, const SourceLocation& from) {
  namespace fs = std::filesystem;
  std::error_code error;
  const fs::file_status status = fs::status(path, error);
  if (error == std::errc::too_many_symbolic_link_levels) {
    throw GraphError(from, "cannot open graph file '" + path +
                               "': too many levels of symbolic links (a symlink loop?)");
  }
  if (status.type() == fs::file_type::not_found) {
    throw GraphError(from, "cannot open graph file '" + path + "': no such file");
  }
  if (error) {
    throw GraphError(from, "cannot open graph file '" + path + "': " + error.message());
  }
  if (fs::is_directory(status)) {
    throw GraphError(from, "'" + path + "' is a folder; expected a graph file");
  }
  if (!fs::is_regular_file(status)) {
    throw GraphError(from, "'" + path + "' is not a regular file; expected a graph file");
  }
  const std::uintmax_t size = fs::file_size(path, error);
  if (!error && size > kMaxGraphFileBytes) {
    throw GraphError(from, "graph file '" + path + "' is " + std::to_string(size >> 20) +
                               " MiB; expected at most " +
                               std::to_string(kMaxGraphFileBytes >> 20) + " MiB");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw GraphError(from, "cannot open graph file '" + path + "'");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw GraphError(from, "cannot read graph file '" + path + "'");
  return text.str();
}

std::string NormaliseGraphText(std::string text) {
  if (text.starts_with("\xEF\xBB\xBF")) text.erase(0, 3);
  if (text.find('\r') == std::string::npos) return text;
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '\r') {
      out += text[i];
    } else if (i + 1 >= text.size() || text[i + 1] != '\n') {
      out += '\n';  // a lone CR ends a line; a CR before an LF is dropped
    }
  }
  return out;
}

bool IsRegularGraphFile(const std::string& path) {
  std::error_code error;
  return std::filesystem::is_regular_file(path, error) && !error;
}

}  // namespace conchrc::planning
