// The planning figures of `conchrc bench`: loading the original library's text format, and the
// engine's cost per event and per suggestion on generated table assemblies of growing size.
#ifndef CONCHRC_APP_BENCH_PLANNING_BENCH_H_
#define CONCHRC_APP_BENCH_PLANNING_BENCH_H_

#include <nlohmann/json.hpp>

namespace conchrc::app::bench {

// Loads the `legs`-leg table assembly written in the original library's text format (9 legs
// took it 311 s, 10 legs did not load in 400 s: the paper's planning library); the best of three.
nlohmann::json PlanningText(int legs);

// Builds the generated `legs`-leg table assembly, then follows the engine's first suggestion for
// at most `max_events` events: load time, microseconds per event and per SuggestUpTo(8).
nlohmann::json PlanningScaling(int legs, int max_events);

}  // namespace conchrc::app::bench

#endif  // CONCHRC_APP_BENCH_PLANNING_BENCH_H_
