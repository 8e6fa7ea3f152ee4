// Regression tests for what fuzz/merge_fuzz.cc found in the readers `conchrc merge` trusts a run
// folder through (issue 20). Each input is the fuzzer's finding reduced by hand.
//
// Finding 1 (fuzz_merge, 2026-12-17): a JSON number beyond a double (`1e400`, the fuzzer's
// `4444E444444`) made nlohmann::json throw out_of_range 406, not parse_error; the readers caught
// only parse_error, so `conchrc merge` died with "internal error" (exit 1). Now each names the
// file (and the events file's line) as bad input: ReportFileError, a std::invalid_argument, exit 2.
#include <fstream>
#include <stdexcept>
#include <string>

#include "app/report/event_log.h"
#include "app/report/manifest.h"
#include "app/report/run_summary.h"
#include "gtest/gtest.h"
#include "temp_folder.h"

namespace conchrc::report {
namespace {

using testing::TempFolder;

template <typename F>
std::string ReportErrorOf(F read) {
  try {
    read();
  } catch (const ReportFileError& error) {
    return error.what();
  }
  return "";
}

TEST(ReportReaderFuzzFinding, ANumberBeyondADoubleInAnEventsFileNamesTheFileAndLine) {
  TempFolder temp;
  const auto path = temp / "events-1.jsonl";
  std::ofstream(path) << "\n{\"t\":4444E444444,\"type\":\"run_start\"}\n";
  const std::string message = ReportErrorOf([&] { ReadEventLog(path); });
  EXPECT_NE(message.find(path.string() + ":2: expected one JSON object per line"),
            std::string::npos)
      << message;
  EXPECT_NE(message.find("number overflow"), std::string::npos) << message;
}

TEST(ReportReaderFuzzFinding, ANumberBeyondADoubleInAManifestNamesTheFile) {
  TempFolder temp;
  const auto path = temp / "manifest.json";
  std::ofstream(path) << "{\"format\": \"conchrc-manifest/1\", \"runs\": [1e400]}\n";
  const std::string message = ReportErrorOf([&] { ReadManifest(path); });
  EXPECT_NE(message.find(path.string() + ": not JSON"), std::string::npos) << message;
  EXPECT_NE(message.find("number overflow parsing '1e400'"), std::string::npos) << message;
}

TEST(ReportReaderFuzzFinding, ANumberBeyondADoubleInASummaryNamesTheFile) {
  TempFolder temp;
  const auto path = temp / "summary.json";
  std::ofstream(path) << "{\"format\": \"conchrc-summary/1\", \"runs\": [{\"makespan\": -1e400}]}";
  const std::string message = ReportErrorOf([&] { ReadSummaryRecords(path); });
  EXPECT_NE(message.find(path.string() + ": not JSON"), std::string::npos) << message;
  EXPECT_NE(message.find("number overflow"), std::string::npos) << message;
}

TEST(ReportReaderFuzzFinding, TheErrorIsBadInputNotAnInternalError) {
  TempFolder temp;
  const auto path = temp / "summary.json";
  std::ofstream(path) << "[1e400]";
  EXPECT_THROW(ReadSummaryRecords(path), std::invalid_argument);
  EXPECT_THROW(ReadManifest(path), std::invalid_argument);
  EXPECT_THROW(ReadEventLog(path), std::invalid_argument);
}

}  // namespace
}  // namespace conchrc::report
