// Fuzz target: the cell file (twin/cell_config.h), parsed as LoadCellConfig parses a file, with
// relative paths resolved against the shipped models/cell folder. Seeds: fuzz/corpus/cell.
#include <cstddef>
#include <cstdint>

#include "fuzz/fuzz_input.h"
#include "twin/cell_config.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  CONCHRC_FUZZ_REJECTS_BAD_INPUT({
    static_cast<void>(conchrc::twin::ParseCellConfig(conchrc::fuzz::AsText(data, size),
                                                     "fuzz_cell.yaml", CONCHRC_MODELS_DIR "/cell"));
  });
  return 0;
}
