#include "twin/mujoco_handles.h"

#include <array>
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
  return data;
}

}  // namespace conchrc::twin
