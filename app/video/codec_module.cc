#include "app/video/codec_module.h"

#include <dlfcn.h>

#include <stdexcept>

namespace conchrc::app::video {
namespace {

const Codecs& Open() {
  const std::filesystem::path path = CodecModulePath();
  // RTLD_LOCAL: the module's libraries serve the module only
  void* module = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (module == nullptr) {
    const char* why = dlerror();
    throw std::runtime_error("cannot load the codec module " + path.string() + ": " +
                             (why != nullptr ? why : "unknown reason"));
  }
  using Entry = const Codecs* (*)();
  const auto entry = reinterpret_cast<Entry>(dlsym(module, "conchrc_codecs"));
  if (entry == nullptr) {
    throw std::runtime_error("the codec module " + path.string() + " has no conchrc_codecs()");
  }
  return *entry();
}

}  // namespace

std::filesystem::path CodecModulePath() { return CONCHRC_CODEC_MODULE; }

const Codecs& LoadCodecs() {
  static const Codecs& codecs = Open();  // a failed load throws and is tried again next time
  return codecs;
}

}  // namespace conchrc::app::video
