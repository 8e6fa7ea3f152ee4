// Fuzz target: one trial file of the HAR dataset format (perception/accel_dataset.h), read by
// ReadAccelTrialFile as `conchrc har train` and `har eval` read every trial. Seeds:
// fuzz/corpus/har_trial.
#include <cstddef>
#include <cstdint>

#include "fuzz/fuzz_input.h"
#include "perception/accel_dataset.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = conchrc::fuzz::WriteInput(data, size, "trial.txt");
  CONCHRC_FUZZ_REJECTS_BAD_INPUT(
      { static_cast<void>(conchrc::perception::ReadAccelTrialFile(path)); });
  return 0;
}
