// The `render` benchmark of `conchrc bench` (app/bench_command.h): the twin's offscreen renderer
// in a record loop against mujoco-record on the same exported model.
#ifndef CONCHRC_APP_BENCH_RENDER_BENCH_H_
#define CONCHRC_APP_BENCH_RENDER_BENCH_H_

#include <nlohmann/json.hpp>

#include "app/bench/bench_options.h"
#include "twin/cell.h"

namespace conchrc::app::bench {

// The "render" JSON object at the size of `cell`'s offscreen buffer (mujoco-record renders the
// whole buffer, so the size is part of the model both sides render): the twin's frame rate and
// CPU per frame against mujoco-record's (the difference of two durations, start-up cancelled;
// repetitions alternated, the fastest of each side, and the median of the per-repetition fps
// ratios). mujoco-record runs on DISPLAY, else on a private Xvfb; when neither it nor a display
// is available the object says so ("reference": "missing: ...") and holds the twin's figures.
nlohmann::json Render(const BenchOptions& options, const twin::Cell& cell);

}  // namespace conchrc::app::bench

#endif  // CONCHRC_APP_BENCH_RENDER_BENCH_H_
