// The `machine` object of `conchrc bench` (always printed first): what the figures were measured
// on.
#ifndef CONCHRC_APP_BENCH_MACHINE_BENCH_H_
#define CONCHRC_APP_BENCH_MACHINE_BENCH_H_

#include <nlohmann/json.hpp>

namespace conchrc::app::bench {

// CPUs, CPU model (/proc/cpuinfo), 1-minute load average (-1 when unknown), UTC date of the run
// and MuJoCo's version number.
nlohmann::json Machine();

}  // namespace conchrc::app::bench

#endif  // CONCHRC_APP_BENCH_MACHINE_BENCH_H_
