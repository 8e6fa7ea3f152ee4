// perception/output_file.h: outputs all or nothing, every write checked, never over a device.
#include "perception/output_file.h"

#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "gtest/gtest.h"
#include "temp_folder.h"

namespace conchrc::perception {
namespace {

namespace fs = std::filesystem;
using testing::ReadFile;
using testing::TempFolder;

// The message of the OutputFileError `write` throws, "" when it throws none.
template <typename F>
std::string ErrorOf(F write) {
  try {
    write();
  } catch (const OutputFileError& error) {
    return error.what();
  }
  return "";
}

std::size_t EntriesIn(const fs::path& folder) {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(folder)) ++n;
  return n;
}

TEST(OutputFile, WritesAndReplacesARegularFile) {
  TempFolder temp;
  WriteFileAtomically(temp / "a.txt", "first");
  WriteFileAtomically(temp / "a.txt", "second");
  EXPECT_EQ(ReadFile(temp / "a.txt"), "second");
  EXPECT_EQ(EntriesIn(temp.path()), 1u);  // no temporary left
}

TEST(OutputFile, NeverReplacesADevice) {
  // as root a rename over /dev/full would turn the device into a regular file (issue 20)
  const std::string message = ErrorOf([] { WriteFileAtomically("/dev/full", "x"); });
  EXPECT_NE(message.find("/dev/full"), std::string::npos) << message;
  EXPECT_NE(message.find("not a regular file"), std::string::npos) << message;
  struct stat status = {};
  ASSERT_EQ(::stat("/dev/full", &status), 0);
  EXPECT_TRUE(S_ISCHR(status.st_mode));
}

TEST(OutputFile, RefusesAFolderAMissingFolderAndALinkLoop) {
  TempFolder temp;
  fs::create_directories(temp / "dir");
  EXPECT_NE(ErrorOf([&] { WriteFileAtomically(temp / "dir", "x"); }).find("is a folder"),
            std::string::npos);
  const std::string missing = ErrorOf([&] { WriteFileAtomically(temp / "no" / "a.txt", "x"); });
  EXPECT_NE(missing.find((temp / "no" / "a.txt").string()), std::string::npos) << missing;
  EXPECT_NE(missing.find("does not exist"), std::string::npos) << missing;
  fs::create_symlink(temp / "loop_b", temp / "loop_a");
  fs::create_symlink(temp / "loop_a", temp / "loop_b");
  const std::string loop = ErrorOf([&] { WriteFileAtomically(temp / "loop_a", "x"); });
  EXPECT_NE(loop.find("symbolic link"), std::string::npos) << loop;
  // create_folders makes the missing one
  WriteFileAtomically(temp / "made" / "a.txt", "x", /*create_folders=*/true);
  EXPECT_EQ(ReadFile(temp / "made" / "a.txt"), "x");
}

TEST(OutputFile, ASymlinkToAFileIsKept) {
  TempFolder temp;
  WriteFileAtomically(temp / "real.txt", "old");
  fs::create_symlink(temp / "real.txt", temp / "link.txt");
  WriteFileAtomically(temp / "link.txt", "new");
  EXPECT_TRUE(fs::is_symlink(temp / "link.txt"));
  EXPECT_EQ(ReadFile(temp / "real.txt"), "new");
}

TEST(OutputFile, ReadOnlyFolderIsNamed) {
  if (::geteuid() == 0) GTEST_SKIP() << "root writes into read-only folders";
  TempFolder temp;
  fs::create_directories(temp / "ro");
  fs::permissions(temp / "ro", fs::perms::owner_read | fs::perms::owner_exec);
  const std::string message = ErrorOf([&] { WriteFileAtomically(temp / "ro" / "a.txt", "x"); });
  fs::permissions(temp / "ro", fs::perms::owner_all);
  EXPECT_NE(message.find("not writable"), std::string::npos) << message;
}

// A write that fails half-way (the file size limit, as a full disk would): the error names the
// path, the old content stays, and no temporary is left. In a child process (setrlimit).
TEST(OutputFile, AFailedWriteLeavesTheOldFileAndNoTemporary) {
  TempFolder temp;
  WriteFileAtomically(temp / "a.txt", "old");
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::signal(SIGXFSZ, SIG_IGN);  // write(2) then fails with EFBIG
    const rlimit limit = {100, 100};
    ::setrlimit(RLIMIT_FSIZE, &limit);
    const std::string message =
        ErrorOf([&] { WriteFileAtomically(temp / "a.txt", std::string(10000, 'x')); });
    const bool named = message.find((temp / "a.txt").string()) != std::string::npos;
    ::_exit(named ? 0 : 1);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  EXPECT_EQ(ReadFile(temp / "a.txt"), "old");
  EXPECT_EQ(EntriesIn(temp.path()), 1u);
  // WriteNewFile likewise removes what it started
  const pid_t second = ::fork();
  if (second == 0) {
    ::signal(SIGXFSZ, SIG_IGN);
    const rlimit limit = {100, 100};
    ::setrlimit(RLIMIT_FSIZE, &limit);
    const std::string message =
        ErrorOf([&] { WriteNewFile(temp / "b.txt", std::string(10000, 'x')); });
    ::_exit(message.empty() ? 1 : 0);
  }
  ASSERT_EQ(::waitpid(second, &status, 0), second);
  EXPECT_EQ(WEXITSTATUS(status), 0);
  EXPECT_FALSE(fs::exists(temp / "b.txt"));
}

}  // namespace
}  // namespace conchrc::perception
