// Output files written all or nothing, every write checked.
//
// Every writer of the project (images, models, datasets, graphs, reports) goes through these, so
// that a full disk, a missing or read-only folder or a device given as the output is one clear
// error naming the path, never an exit 0 with a 0-byte file, a leftover temporary, or a device
// node replaced by a regular file. It lives in perception, the lowest module both twin and app
// link (its gesture models and datasets were the first users); it needs nothing of perception.
#ifndef CONCHRC_PERCEPTION_OUTPUT_FILE_H_
#define CONCHRC_PERCEPTION_OUTPUT_FILE_H_

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

namespace conchrc::perception {

// An output path that cannot be written: the message names the path and why (strerror).
// Bad input in the project's sense (a path the user gave): the CLI maps it to exit code 2.
class OutputFileError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// Where WriteFileAtomically writes for `path`: `path` itself when it is absent or a regular
// file, the regular file a symbolic link points to (so the link stays), else it throws
// OutputFileError (a folder, a device such as /dev/full, a FIFO, a socket, a symlink loop or a
// dangling link: nothing may be renamed over those). With `create_folders` a missing parent
// folder is created, else it must exist; either way it must be a folder.
std::filesystem::path ResolveOutputPath(const std::filesystem::path& path,
                                        bool create_folders = false);

// Writes `bytes` to `path` all or nothing: into a new temporary sibling (`<name>.partial-<pid>`,
// created exclusively), every write(2), fsync(2) and close(2) checked, then renamed over the
// resolved target (ResolveOutputPath). On any failure the temporary is removed, the target is
// unchanged and OutputFileError names `path` and the reason.
void WriteFileAtomically(const std::filesystem::path& path, std::string_view bytes,
                         bool create_folders = false);

// Writes `bytes` to a new file `path` (which must not exist: O_EXCL), every write, fsync and
// close checked; on failure removes it and throws OutputFileError. For files inside a staging
// folder that is renamed as a whole.
void WriteNewFile(const std::filesystem::path& path, std::string_view bytes);

}  // namespace conchrc::perception

#endif  // CONCHRC_PERCEPTION_OUTPUT_FILE_H_
