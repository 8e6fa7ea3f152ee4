// Not a test: writes a synthetic wrist-accelerometer dataset in the public dataset format, for
// `conchrc har train` / `conchrc har eval` and docs/benchmarks.md, until the twin records its
// operator's trials.
//   har_synthetic_dataset OUT_DIR [seed] [model_trials] [test_trials]
// OUT_DIR/pick_up_MODEL, put_down_MODEL: model_trials each (default 20);
// OUT_DIR/pick_up, put_down: test_trials each (default 40), other seeds than the model trials;
// OUT_DIR/idle, lateral_swing, wrist_twist, shake: test_trials / 2 each (unrelated motion).
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>

#include "perception/accel_dataset.h"
#include "tests/perception/har_synthetic_wrist.h"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s OUT_DIR [seed] [model_trials] [test_trials]\n", argv[0]);
    return 2;
  }
  namespace p = conchrc::perception;
  using p::testing::WristMotion;
  const std::filesystem::path out = argv[1];
  const std::uint64_t seed = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 1;
  const int model_trials = argc > 3 ? std::atoi(argv[3]) : 20;
  const int test_trials = argc > 4 ? std::atoi(argv[4]) : 40;
  std::mt19937_64 rng(seed);
  const auto write = [&](WristMotion motion, const std::string& folder, int count) {
    for (int i = 0; i < count; ++i) {
      char name[32];
      std::snprintf(name, sizeof name, "trial-%03d.txt", i + 1);
      p::WriteAccelTrialFile(out / folder / name, p::testing::MakeWristTrial(motion, rng));
    }
  };
  try {
    write(WristMotion::kPickUp, "pick_up_MODEL", model_trials);
    write(WristMotion::kPutDown, "put_down_MODEL", model_trials);
    // test trials are named apart from model trials (the reader holds out same-named files).
    const auto write_test = [&](WristMotion motion, int count) {
      for (int i = 0; i < count; ++i) {
        char name[32];
        std::snprintf(name, sizeof name, "test-%03d.txt", i + 1);
        p::WriteAccelTrialFile(out / p::testing::WristMotionName(motion) / name,
                               p::testing::MakeWristTrial(motion, rng));
      }
    };
    write_test(WristMotion::kPickUp, test_trials);
    write_test(WristMotion::kPutDown, test_trials);
    for (const WristMotion m : {WristMotion::kIdle, WristMotion::kLateralSwing,
                                WristMotion::kWristTwist, WristMotion::kShake}) {
      write_test(m, test_trials / 2);
    }
  } catch (const std::invalid_argument& error) {
    std::fprintf(stderr, "%s\n", error.what());
    return 2;
  }
  std::printf("wrote %s\n", out.string().c_str());
  return 0;
}
