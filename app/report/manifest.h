// manifest.json: what is needed to repeat a run folder's runs exactly.
//
// {"format": "conchrc-manifest/1", "project_version", "mujoco_version" (mj_versionString),
//  "mujoco_version_number" (mj_version), "config" (the resolved configuration, as the caller
//  gives it), "batch" (seeds, shard, jobs, or the merged folders), "model_hash" (when every run
//  used the same model, else null), "runs": [{"seed", "mode", "model_hash", "events"}]}
#ifndef CONCHRC_APP_REPORT_MANIFEST_H_
#define CONCHRC_APP_REPORT_MANIFEST_H_

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/report/run_summary.h"

namespace conchrc::report {

std::string ProjectVersion();  // CMake's PROJECT_VERSION
std::string MujocoVersion();   // mj_versionString() of the linked library

nlohmann::json MakeManifest(const nlohmann::json& config, const std::vector<RunRecord>& runs,
                            const nlohmann::json& batch);

// Reads a manifest.json; throws ReportFileError naming the file when it is missing or not a
// manifest.
nlohmann::json ReadManifest(const std::filesystem::path& path);

// Throws ReportFileError naming both manifests when they describe different configurations:
// `config` (without a top-level "seed", which differs between shards by design), project
// version or MuJoCo version, or the model hash of a run of the same seed and mode (each seed
// draws its own placement, so runs of different seeds may have different models). Statistics
// over different configurations would mean nothing.
void RequireSameConfiguration(const nlohmann::json& first, const std::string& first_name,
                              const nlohmann::json& other, const std::string& other_name);

}  // namespace conchrc::report

#endif  // CONCHRC_APP_REPORT_MANIFEST_H_
