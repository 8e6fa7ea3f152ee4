// Fuzz target: the AND/OR text format (planning/text_format.h) as `conchrc graph check` loads
// it: LoadModel on a .txt file, then the engine over the model. Lower layers resolve beside the
// input: the repository's tests/data/planning/hier files and qr_check.txt are copied there once,
// so an input may refine an arc by `qr_check`, `sub/middle` or `leaf` (or by `top`, itself: a
// cycle). Seeds: fuzz/corpus/text_graph.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>

#include "fuzz/fuzz_input.h"
#include "planning/engine.h"
#include "planning/yaml_format.h"

namespace {

void CopyLowerLayers() {
  namespace fs = std::filesystem;
  const fs::path data = CONCHRC_TEST_DATA_DIR "/planning";
  const fs::path& dir = conchrc::fuzz::ScratchDir();
  fs::copy(data / "hier", dir, fs::copy_options::recursive | fs::copy_options::skip_existing);
  fs::remove(dir / "top.txt");  // the input's own name
  fs::copy_file(data / "qr_check.txt", dir / "qr_check.txt", fs::copy_options::skip_existing);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool copied = (CopyLowerLayers(), true);
  static_cast<void>(copied);
  const auto path = conchrc::fuzz::WriteInput(data, size, "top.txt");
  CONCHRC_FUZZ_REJECTS_BAD_INPUT({
    const conchrc::planning::Engine engine(std::make_shared<const conchrc::planning::Model>(
        conchrc::planning::LoadModel(path.string())));
    static_cast<void>(engine.remaining_cost());
  });
  return 0;
}
