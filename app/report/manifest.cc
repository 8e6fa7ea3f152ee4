#include "app/report/manifest.h"

#include <mujoco/mujoco.h>

#include <fstream>
#include <set>

#include "app/report/event_log.h"

#ifndef CONCHRC_VERSION
#error "CONCHRC_VERSION must be defined by the build"
#endif

namespace conchrc::report {
namespace {

using nlohmann::json;

json ComparableConfig(const json& manifest) {
  json config = manifest.contains("config") ? manifest.at("config") : json();
  if (config.is_object()) config.erase("seed");
  return config;
}

}  // namespace

std::string ProjectVersion() { return CONCHRC_VERSION; }

std::string MujocoVersion() { return mj_versionString(); }

json MakeManifest(const json& config, const std::vector<RunRecord>& runs, const json& batch) {
  json run_list = json::array();
  std::set<std::string> hashes;
  for (const RunRecord& run : runs) {
    run_list.push_back({{"seed", run.seed},
                        {"mode", ToString(run.mode)},
                        {"model_hash", run.model_hash},
                        {"events", run.events_file}});
    hashes.insert(run.model_hash);
  }
  return {{"format", "conchrc-manifest/1"},
          {"project_version", ProjectVersion()},
          {"mujoco_version", MujocoVersion()},
          {"mujoco_version_number", mj_version()},
          {"config", config},
          {"batch", batch},
          {"model_hash", hashes.size() == 1 ? json(*hashes.begin()) : json()},
          {"runs", run_list}};
}

json ReadManifest(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ReportFileError("cannot read " + path.string());
  json manifest;
  try {
    manifest = json::parse(in);
  } catch (const json::exception& error) {
    // parse_error, and out_of_range for a number beyond a double (1e400; found by fuzz/merge)
    throw ReportFileError(path.string() + ": not JSON: " + error.what());
  }
  const auto format = manifest.find("format");
  if (!manifest.is_object() || format == manifest.end() || *format != "conchrc-manifest/1") {
    throw ReportFileError(path.string() + ": expected \"format\": \"conchrc-manifest/1\"");
  }
  return manifest;
}

void RequireSameConfiguration(const json& first, const std::string& first_name, const json& other,
                              const std::string& other_name) {
  const auto differ = [&](const char* what) {
    throw ReportFileError(other_name + " and " + first_name + " differ in " + what +
                          ": runs of different configurations cannot share one summary");
  };
  if (ComparableConfig(first) != ComparableConfig(other)) differ("`config`");
  for (const char* key : {"project_version", "mujoco_version"}) {
    if (first.value(key, json()) != other.value(key, json())) differ(key);
  }
  // Model hashes are compared run by run for the same seed and mode only: the seed draws the
  // objects' placement and labels, so runs of different seeds of one configuration have
  // different models (comparing the folders' single hashes made `conchrc run --runs 4 --jobs 2`
  // refuse its own shards).
  const json none = json::array();
  for (const json& x : first.value("runs", none)) {
    for (const json& y : other.value("runs", none)) {
      if (x.value("seed", json()) == y.value("seed", json()) &&
          x.value("mode", json()) == y.value("mode", json()) &&
          x.value("model_hash", json()) != y.value("model_hash", json())) {
        differ("model_hash");
      }
    }
  }
}

}  // namespace conchrc::report
