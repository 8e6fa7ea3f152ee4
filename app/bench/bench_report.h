// The human-readable table `conchrc bench` prints after its JSON lines (app/bench_command.h),
// from those JSON objects.
#ifndef CONCHRC_APP_BENCH_BENCH_REPORT_H_
#define CONCHRC_APP_BENCH_BENCH_REPORT_H_

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace conchrc::app::bench {

// `key` of `object` printed with the printf `format` (one double), or "-" when the object has
// no such number (a figure a missing reference did not give).
std::string Number(const nlohmann::json& object, const char* key, const char* format);

// The table: a header, one or more rows per benchmark object in the order given (by its
// "benchmark" name: machine, physics_loop, render, memory, scenario, planning_text_load,
// planning_scaling; objects of other names print no row), and under any object whose
// "reference" starts with "missing" that reference's text. Starts with an empty line.
std::string FormatTable(const std::vector<nlohmann::json>& results);

}  // namespace conchrc::app::bench

#endif  // CONCHRC_APP_BENCH_BENCH_REPORT_H_
