// Helpers shared by the libFuzzer targets of fuzz/ (issue 20): the input as a file where the
// parser under test reads a path, and the rule that separates a rejection from a finding.
//
// A target calls the project's real entry point and returns 0 when it either accepts the input
// or rejects it with an exception derived from std::invalid_argument (the project's bad-input
// contract, exit 2). Every other outcome is a finding: libFuzzer reports an uncaught exception
// as a deadly signal (std::terminate), and a crash, ASan/UBSan report, leak, timeout or an
// allocation past -rss_limit_mb as itself.
#ifndef CONCHRC_FUZZ_FUZZ_INPUT_H_
#define CONCHRC_FUZZ_FUZZ_INPUT_H_

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

namespace conchrc::fuzz {

// A folder of this process's own under $TMPDIR (or /tmp), made once and reused by every input.
inline const std::filesystem::path& ScratchDir() {
  static const std::filesystem::path dir = [] {
    const char* tmp = std::getenv("TMPDIR");
    std::string pattern =
        std::string(tmp != nullptr && *tmp != '\0' ? tmp : "/tmp") + "/conchrc-fuzz-XXXXXX";
    if (mkdtemp(pattern.data()) == nullptr) std::abort();  // the harness, not the input
    return std::filesystem::path(pattern);
  }();
  return dir;
}

// Writes the input as `name` in the scratch folder and returns its path.
inline std::filesystem::path WriteInput(const std::uint8_t* data, std::size_t size,
                                        const std::string& name) {
  const std::filesystem::path path = ScratchDir() / name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) std::abort();  // the harness, not the input
  return path;
}

inline std::string AsText(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

}  // namespace conchrc::fuzz

// Runs `body`; a std::invalid_argument (the project's bad-input errors all derive from it) is a
// normal rejection, anything else escapes to libFuzzer as a finding.
#define CONCHRC_FUZZ_REJECTS_BAD_INPUT(body) \
  do {                                       \
    try {                                    \
      body;                                  \
    } catch (const std::invalid_argument&) { \
    }                                        \
  } while (false)

#endif  // CONCHRC_FUZZ_FUZZ_INPUT_H_
