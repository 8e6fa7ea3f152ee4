#include "app/bench/machine_bench.h"

#include <mujoco/mujoco.h>

#include <cstdlib>
#include <ctime>
#include <fstream>
#include <string>
#include <thread>

namespace conchrc::app::bench {

using nlohmann::json;

json Machine() {
  std::string model;
  std::ifstream cpuinfo("/proc/cpuinfo");
  for (std::string line; std::getline(cpuinfo, line);) {
    if (line.rfind("model name", 0) == 0) {
      model = line.substr(line.find(':') + 2);
      break;
    }
  }
  double load[3] = {0, 0, 0};
  if (getloadavg(load, 3) != 3) load[0] = load[1] = load[2] = -1;
  char date[32];
  const std::time_t now = std::time(nullptr);
  std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  return {{"benchmark", "machine"}, {"cpus", static_cast<int>(std::thread::hardware_concurrency())},
          {"cpu_model", model},     {"load_average_1min", load[0]},
          {"date_utc", date},       {"mujoco_version", mj_version()}};
}

}  // namespace conchrc::app::bench
