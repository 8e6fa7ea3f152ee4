// Owning wrappers for MuJoCo's C handles, the virtual file system, and loading from memory.
//
// MuJoCo 2.2.2 has no model-editing API: the twin writes MJCF text, puts it and its assets
// (textures) into an in-memory VFS and compiles from there, so nothing is written beside the
// user's files.
#ifndef CONCHRC_TWIN_MUJOCO_HANDLES_H_
#define CONCHRC_TWIN_MUJOCO_HANDLES_H_

#include <mujoco/mujoco.h>

#include <cstddef>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>

#include "control/mujoco_ptr.h"

namespace conchrc::twin {

using control::MjDataPtr;
using control::MjModelPtr;

// A model that MuJoCo refused to compile: the message is MuJoCo's, prefixed by what was loaded.
// Bad user input, hence std::invalid_argument (the CLI exits with code 2).
class ModelError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// An owning in-memory file system for MJCF text and assets. Non-copyable: mjVFS holds raw
// buffers (and is about 2 MB, so it lives on the heap).
class Vfs {
 public:
  Vfs();
  ~Vfs();
  Vfs(const Vfs&) = delete;
  Vfs& operator=(const Vfs&) = delete;

  // Adds a file under `name` (no directory part: MuJoCo strips paths when looking files up).
  // Throws std::logic_error on a repeated name or a full VFS (2000 files): both are bugs of the
  // caller, not user input.
  void AddFile(std::string_view name, std::span<const std::byte> bytes);
  void AddFile(std::string_view name, std::string_view text);

  const mjVFS* get() const { return vfs_.get(); }
  int size() const;

 private:
  std::unique_ptr<mjVFS> vfs_;
};

// Compiles the MJCF file `main_file` found in `vfs`. `what` names the source in error messages
// (for example the cell file the MJCF was assembled from). Throws ModelError with MuJoCo's text.
MjModelPtr LoadModel(const Vfs& vfs, std::string_view main_file, std::string_view what);

// Compiles an MJCF string with no assets (small inline models, mostly in tests).
MjModelPtr LoadModelFromString(std::string_view mjcf, std::string_view what = "inline MJCF");

// Loads an MJCF or MJB file from disk. Throws ModelError naming the path.
MjModelPtr LoadModelFromFile(const std::string& path);

// Allocates data for `model` and resets it (to keyframe `key` when key >= 0), forward-computed,
// with the pages of its buffer that hold only zeros given back (ReleaseZeroPages) unless
// mju_user_malloc is set.
MjDataPtr MakeData(const mjModel& model, int key = -1);

// Gives the whole pages of [begin, begin + size) that hold only zeros back to the kernel
// (madvise MADV_DONTNEED): `begin` must be private anonymous memory (glibc's heap or mappings)
// that no other thread writes meanwhile; it then reads as zeros as before, and is resident again
// only where it is written. Bytes of partial pages at either end are never touched. Returns the
// bytes given back. Why: mj_makeData zeroes buffers sized for the most constraint rows a model
// may have.
std::size_t ReleaseZeroPages(void* begin, std::size_t size);

}  // namespace conchrc::twin

#endif  // CONCHRC_TWIN_MUJOCO_HANDLES_H_
