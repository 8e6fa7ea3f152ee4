#include "twin/mujoco_handles.h"

#include <sys/mman.h>
#include <unistd.h>

#include <array>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "twin/mujoco_hooks.h"

namespace conchrc::twin {
namespace {

constexpr int kErrorBufferSize = 1024;

}  // namespace

Vfs::Vfs() : vfs_(std::make_unique<mjVFS>()) { mj_defaultVFS(vfs_.get()); }

Vfs::~Vfs() { mj_deleteVFS(vfs_.get()); }

void Vfs::AddFile(std::string_view name, std::span<const std::byte> bytes) {
  const std::string file_name(name);
  if (name.empty() || name.size() >= mjMAXVFSNAME) {
    throw std::logic_error("Vfs::AddFile: bad file name '" + file_name + "'");
  }
  // mj_makeEmptyFileVFS rejects size 0; an empty asset is still a valid (empty) file to us.
  const int size = bytes.empty() ? 1 : static_cast<int>(bytes.size());
  const int status = mj_makeEmptyFileVFS(vfs_.get(), file_name.c_str(), size);
  if (status == 1) throw std::logic_error("Vfs::AddFile: the VFS is full at '" + file_name + "'");
  if (status == 2) throw std::logic_error("Vfs::AddFile: repeated file name '" + file_name + "'");
  const int index = mj_findFileVFS(vfs_.get(), file_name.c_str());
  if (index < 0) throw std::logic_error("Vfs::AddFile: file vanished: '" + file_name + "'");
  if (bytes.empty()) {
    std::memset(vfs_->filedata[index], 0, 1);
  } else {
    std::memcpy(vfs_->filedata[index], bytes.data(), bytes.size());
  }
}

void Vfs::AddFile(std::string_view name, std::string_view text) {
  AddFile(name, std::as_bytes(std::span<const char>(text.data(), text.size())));
}

int Vfs::size() const { return vfs_->nfile; }

MjModelPtr LoadModel(const Vfs& vfs, std::string_view main_file, std::string_view what) {
  InstallMujocoHooks();
  std::array<char, kErrorBufferSize> error{};
  const std::string file(main_file);
  MjModelPtr model(mj_loadXML(file.c_str(), vfs.get(), error.data(), kErrorBufferSize));
  if (!model) {
    throw ModelError(std::string(what) + ": MuJoCo could not compile the model: " + error.data());
  }
  return model;
}

MjModelPtr LoadModelFromString(std::string_view mjcf, std::string_view what) {
  Vfs vfs;
  vfs.AddFile("model.xml", mjcf);
  return LoadModel(vfs, "model.xml", what);
}

MjModelPtr LoadModelFromFile(const std::string& path) {
  InstallMujocoHooks();
  if (!std::filesystem::is_regular_file(path)) {
    throw ModelError(path + ": no such model file");
  }
  std::array<char, kErrorBufferSize> error{};
  MjModelPtr model;
  if (std::filesystem::path(path).extension() == ".mjb") {
    model.reset(mj_loadModel(path.c_str(), nullptr));
    if (!model) throw ModelError(path + ": MuJoCo could not load the binary model");
  } else {
    model.reset(mj_loadXML(path.c_str(), nullptr, error.data(), kErrorBufferSize));
    if (!model) throw ModelError(path + ": MuJoCo could not compile the model: " + error.data());
  }
  return model;
}

std::size_t ReleaseZeroPages(void* begin, std::size_t size) {
  static const std::size_t page = static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
  const std::uintptr_t start = reinterpret_cast<std::uintptr_t>(begin);
  const std::uintptr_t first = (start + page - 1) / page * page;
  const std::uintptr_t end = (start + size) / page * page;
  const auto is_zero = [&](std::uintptr_t at) {
    const auto* words = reinterpret_cast<const std::uint64_t*>(at);
    for (std::size_t i = 0; i < page / sizeof(std::uint64_t); ++i) {
      if (words[i] != 0) return false;
    }
    return true;
  };
  std::size_t released = 0;
  std::uintptr_t run = 0;  // start of the current run of zero pages, 0 when none
  const auto flush = [&](std::uintptr_t until) {
    if (run == 0) return;
    // anonymous private memory (the heap, malloc's mappings) reads back as zeros after this
    if (madvise(reinterpret_cast<void*>(run), until - run, MADV_DONTNEED) == 0) {
      released += until - run;
    }
    run = 0;
  };
  for (std::uintptr_t at = first; at + page <= end; at += page) {
    if (is_zero(at)) {
      if (run == 0) run = at;
    } else {
      flush(at);
    }
  }
  flush(end);
  return released;
}

MjDataPtr MakeData(const mjModel& model, int key) {
  MjDataPtr data(mj_makeData(&model));
  if (!data) throw std::runtime_error("mj_makeData failed (out of memory?)");
  if (key >= 0) {
    if (key >= model.nkey) throw std::logic_error("MakeData: keyframe index out of range");
    mj_resetDataKeyframe(&model, data.get(), key);
  } else {
    mj_resetData(&model, data.get());
  }
  mj_forward(&model, data.get());
  // MuJoCo 2.2.2 sizes the constraint arrays by njmax (efc_AR alone is njmax^2 doubles: 37 MB of
  // the 69 MB buffer at 32 objects) and zeroes the whole buffer, which makes it resident; a step
  // writes the rows it has (nefc, a few hundred), so most of those pages stay zero for good.
  // Safe because the buffer is private anonymous memory this data alone uses: MuJoCo's own
  // allocator is glibc's posix_memalign (brk heap, arena heaps or a mapping of its own, all
  // MAP_PRIVATE | MAP_ANONYMOUS), and only whole pages inside the block are given back, so no
  // allocator header or neighbouring block shares them. A user allocator may hand out other
  // memory (a shared or file mapping would lose its bytes' meaning), so then nothing is given back.
  if (mju_user_malloc == nullptr) {
    ReleaseZeroPages(data->buffer, static_cast<std::size_t>(data->nbuffer));
  }
  return data;
}

}  // namespace conchrc::twin
