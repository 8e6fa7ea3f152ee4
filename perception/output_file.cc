#include "perception/output_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <system_error>

namespace conchrc::perception {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void Fail(const fs::path& path, const std::string& why) {
  throw OutputFileError("cannot write " + path.string() + ": " + why);
}

std::string Errno(int error) { return std::strerror(error); }

// Writes all of `bytes` to `fd`, fsyncs and closes it; the errno of the first failure, else 0.
int WriteAll(int fd, std::string_view bytes) {
  std::size_t done = 0;
  int error = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      error = errno;
      break;
    }
    done += static_cast<std::size_t>(n);
  }
  // a full disk may only show when the data reaches it (delayed allocation): fsync, close
  if (error == 0 && ::fsync(fd) != 0 && errno != EINVAL) error = errno;
  if (::close(fd) != 0 && error == 0 && errno != EINTR) error = errno;
  return error;
}

}  // namespace

fs::path ResolveOutputPath(const fs::path& path, bool create_folders) {
  if (path.empty()) throw OutputFileError("output path is empty");
  std::error_code error;
  fs::path target = path;
  const fs::file_status link = fs::symlink_status(path, error);
  if (link.type() == fs::file_type::symlink) {
    target = fs::canonical(path, error);
    if (error) Fail(path, "a symbolic link that does not lead to a file (" + error.message() + ")");
  }
  const fs::file_status status = fs::status(target, error);
  if (status.type() != fs::file_type::not_found && status.type() != fs::file_type::regular) {
    if (error && status.type() == fs::file_type::none) Fail(path, error.message());
    Fail(path, status.type() == fs::file_type::directory
                   ? "it is a folder, expected a file"
                   : "it exists and is not a regular file (a device, FIFO or socket); refusing "
                     "to replace it");
  }
  const fs::path parent = target.has_parent_path() ? target.parent_path() : fs::path(".");
  if (create_folders) {
    fs::create_directories(parent, error);
    if (error) Fail(path, "cannot create the folder " + parent.string() + ": " + error.message());
  }
  const fs::file_status folder = fs::status(parent, error);
  if (folder.type() == fs::file_type::not_found) {
    Fail(path, "the folder " + parent.string() + " does not exist");
  }
  if (folder.type() != fs::file_type::directory) Fail(path, parent.string() + " is not a folder");
  if (::access(parent.c_str(), W_OK | X_OK) != 0) {
    Fail(path, "the folder " + parent.string() + " is not writable (" + Errno(errno) + ")");
  }
  return target;
}

void WriteNewFile(const fs::path& path, std::string_view bytes) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) Fail(path, Errno(errno));
  const int error = WriteAll(fd, bytes);
  if (error != 0) {
    ::unlink(path.c_str());
    Fail(path, Errno(error));
  }
}

void WriteFileAtomically(const fs::path& path, std::string_view bytes, bool create_folders) {
  const fs::path target = ResolveOutputPath(path, create_folders);
  fs::path temporary = target;
  temporary += ".partial-" + std::to_string(::getpid());
  ::unlink(temporary.c_str());  // a leftover of an earlier process with this pid
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) Fail(path, "cannot create " + temporary.string() + ": " + Errno(errno));
  const int error = WriteAll(fd, bytes);
  if (error != 0) {
    ::unlink(temporary.c_str());
    Fail(path, Errno(error));
  }
  // the target may have become something else meanwhile: rename only over a file or nothing
  struct stat now = {};
  if (::lstat(target.c_str(), &now) == 0 && !S_ISREG(now.st_mode)) {
    ::unlink(temporary.c_str());
    Fail(path, "it is no longer a regular file; refusing to replace it");
  }
  if (::rename(temporary.c_str(), target.c_str()) != 0) {
    const int rename_error = errno;
    ::unlink(temporary.c_str());
    Fail(path, "cannot rename " + temporary.string() + " to it: " + Errno(rename_error));
  }
}

}  // namespace conchrc::perception
