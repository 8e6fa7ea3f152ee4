#include "app/bench/bench_report.h"

#include <cstdio>
#include <string>

#include "app/report/string_format.h"

namespace conchrc::app::bench {

using nlohmann::json;
using report::Appendf;

std::string Number(const json& object, const char* key, const char* format) {
  if (!object.contains(key) || !object[key].is_number()) return "-";
  char text[64];
  std::snprintf(text, sizeof text, format, object[key].get<double>());
  return text;
}

std::string FormatTable(const std::vector<json>& results) {
  std::string text;
  Appendf(&text, "\n%-30s %-22s %-22s %-8s\n", "benchmark", "twin", "reference", "ratio");
  Appendf(&text, "%s\n", std::string(84, '-').c_str());
  for (const json& r : results) {
    const std::string name = r["benchmark"];
    if (name == "machine") {
      Appendf(&text, "machine: %d CPUs, %s, load %.1f, %s, MuJoCo %d\n", r["cpus"].get<int>(),
              r["cpu_model"].get<std::string>().c_str(), r["load_average_1min"].get<double>(),
              r["date_utc"].get<std::string>().c_str(), r["mujoco_version"].get<int>());
    } else if (name == "physics_loop") {
      Appendf(&text, "%-30s %-22s %-22s %-8s\n", "physics loop [ms/step]",
              Number(r, "twin_ms_per_step", "%.4f").c_str(),
              (Number(r, "testspeed_ms_per_step", "%.4f") + " testspeed").c_str(),
              Number(r, "ratio", "%.3f").c_str());
      Appendf(&text, "%-30s %-22s %-22s %-8s\n", "  vs bare mj_step in process",
              Number(r, "twin_ms_per_step", "%.4f").c_str(),
              Number(r, "bare_in_process_ms_per_step", "%.4f").c_str(),
              Number(r, "ratio_vs_bare_in_process", "%.3f").c_str());
    } else if (name == "render") {
      const std::string size =
          std::to_string(r["width"].get<int>()) + "x" + std::to_string(r["height"].get<int>());
      Appendf(&text, "%-30s %-22s %-22s %-8s\n", ("render " + size + " [fps]").c_str(),
              Number(r, "twin_fps", "%.2f").c_str(),
              (Number(r, "record_fps", "%.2f") + " mujoco-record").c_str(),
              Number(r, "ratio", "%.3f").c_str());
      Appendf(&text, "%-30s %-22s\n", "  fps ratio, median of pairs",
              Number(r, "fps_ratio_median", "%.3f").c_str());
      Appendf(&text, "%-30s %-22s %-22s %-8s\n", "  CPU ms per frame",
              Number(r, "twin_cpu_ms_per_frame", "%.1f").c_str(),
              Number(r, "record_cpu_ms_per_frame", "%.1f").c_str(),
              Number(r, "cpu_ratio", "%.3f").c_str());
    } else if (name == "memory") {
      Appendf(&text, "%-30s %-22s\n", "peak RSS, conchrc run [MiB]",
              Number(r, "peak_rss_mib", "%.1f").c_str());
    } else if (name == "scenario") {
      Appendf(&text, "%-30s %-22s %-22s %-8s\n", "default run, real-time factor",
              Number(r, "real_time_factor", "%.1f").c_str(),
              (Number(r, "bare_loop_real_time_factor", "%.1f") + " bare loop").c_str(),
              Number(r, "overhead_vs_bare_loop", "%.2f").c_str());
      Appendf(&text, "%-30s %-22s %-22s %-8s\n", "  same, CPU time",
              Number(r, "real_time_factor_cpu", "%.1f").c_str(),
              (Number(r, "bare_loop_real_time_factor_cpu", "%.1f") + " bare loop").c_str(),
              Number(r, "overhead_vs_bare_loop_cpu", "%.2f").c_str());
      Appendf(&text, "%-30s %-22s %-22s %-8s\n", "  vs mujoco-testspeed",
              Number(r, "real_time_factor", "%.1f").c_str(),
              Number(r, "testspeed_real_time_factor", "%.1f").c_str(),
              Number(r, "overhead_vs_testspeed", "%.2f").c_str());
      Appendf(&text, "%-30s %-22s\n", "  peak RSS [MiB]",
              Number(r, "peak_rss_mib", "%.1f").c_str());
    } else if (name == "planning_text_load") {
      Appendf(&text, "%-30s %-22s\n",
              ("planning " + std::to_string(r["legs"].get<int>()) + "-leg text load [ms]").c_str(),
              Number(r, "load_ms", "%.3f").c_str());
    } else if (name == "planning_scaling") {
      Appendf(&text, "%-30s %-22s\n",
              ("planning " + std::to_string(r["nodes"].get<std::size_t>()) + " nodes [ms/us/us]")
                  .c_str(),
              (Number(r, "load_ms", "%.2f") + " / " + Number(r, "event_us", "%.2f") + " / " +
               Number(r, "suggest8_us", "%.2f"))
                  .c_str());
    }
    if (r.contains("reference") && r["reference"].get<std::string>().rfind("missing", 0) == 0) {
      Appendf(&text, "  %s\n", r["reference"].get<std::string>().c_str());
    }
  }
  return text;
}

}  // namespace conchrc::app::bench
