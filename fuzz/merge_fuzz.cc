// Fuzz target: the readers `conchrc merge` trusts a source run folder through
// (app/report/manifest.h, run_summary.h, event_log.h): the input read as a manifest.json, as a
// summary.json and as an events file. Seeds: fuzz/corpus/merge (files of a real run folder).
#include <cstddef>
#include <cstdint>

#include "app/report/event_log.h"
#include "app/report/manifest.h"
#include "app/report/run_summary.h"
#include "fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = conchrc::fuzz::WriteInput(data, size, "input.json");
  CONCHRC_FUZZ_REJECTS_BAD_INPUT({ static_cast<void>(conchrc::report::ReadManifest(path)); });
  CONCHRC_FUZZ_REJECTS_BAD_INPUT({ static_cast<void>(conchrc::report::ReadSummaryRecords(path)); });
  CONCHRC_FUZZ_REJECTS_BAD_INPUT({ static_cast<void>(conchrc::report::ReadEventLog(path)); });
  return 0;
}
