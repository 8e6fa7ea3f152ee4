// Fuzz target: the scenario file (app/scenario/scenario_config.h), parsed as LoadScenarioConfig
// parses a file, relative paths against the shipped models/scenario folder. Seeds:
// fuzz/corpus/scenario.
#include <cstddef>
#include <cstdint>

#include "app/scenario/scenario_config.h"
#include "fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  CONCHRC_FUZZ_REJECTS_BAD_INPUT({
    static_cast<void>(conchrc::app::ParseScenarioConfig(
        conchrc::fuzz::AsText(data, size), "fuzz_scenario.yaml", CONCHRC_MODELS_DIR "/scenario"));
  });
  return 0;
}
