// Fuzz target: the HAR model file (perception/gesture_model.h, LoadGestureModels), then what
// `conchrc har eval` does with a loaded set: the set's checks and one short trial classified by
// it (so a model that loads but cannot be used is found too). Seeds: fuzz/corpus/har_model.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "fuzz/fuzz_input.h"
#include "perception/accel_dataset.h"
#include "perception/gesture_classifier.h"
#include "perception/gesture_model.h"

namespace {

// Two seconds of a wrist at rest, then a swing: enough samples for the shipped models' windows.
conchrc::perception::AccelTrial ShortTrial() {
  conchrc::perception::AccelTrial trial;
  trial.sample_rate_hz = conchrc::perception::kDatasetSampleRateHz;
  trial.source = "fuzz trial";
  trial.accel_g.resize(3, 96);
  for (int i = 0; i < 96; ++i) {
    const int swing = i < 64 ? 0 : (i % 8) - 4;
    trial.accel_g.col(i) << conchrc::perception::DecodeAccel(31 + swing),
        conchrc::perception::DecodeAccel(31), conchrc::perception::DecodeAccel(52 - swing);
  }
  return trial;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const conchrc::perception::AccelTrial trial = ShortTrial();
  const auto path = conchrc::fuzz::WriteInput(data, size, "models.txt");
  CONCHRC_FUZZ_REJECTS_BAD_INPUT({
    const std::vector<conchrc::perception::GestureModel> models =
        conchrc::perception::LoadGestureModels(path);
    conchrc::perception::ValidateModelSet(models);
    static_cast<void>(conchrc::perception::ClassifyTrial(models, trial));
  });
  return 0;
}
