#pragma once
// Output files are written whole or not at all: the bytes go to a temporary with a unique name in
// the target's directory, are fsync'ed, and the temporary is renamed over the target (then the
// directory is fsync'ed). A crash leaves the old file or the new one, never a mix; concurrent
// writers never share a temporary.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/parameter_error.hpp"

namespace stickslip {

class StagedFile {
 public:
  // Writes `bytes` to the temporary and fsyncs it; throws std::runtime_error (nothing left behind).
  StagedFile(const std::filesystem::path& target, const std::string& bytes) : target_(target) {
    const auto dir = target.has_parent_path() ? target.parent_path() : std::filesystem::path(".");
    std::string tmpl = (dir / ("." + target.filename().string() + ".XXXXXX")).string();
    std::vector<char> name(tmpl.begin(), tmpl.end());
    name.push_back('\0');
    const int fd = ::mkstemp(name.data());
    if (fd < 0) throw std::runtime_error("cannot write " + target.string() + ": " + std::strerror(errno));
    temp_ = name.data();
    const mode_t mask = ::umask(0);  // mkstemp creates 0600; give the file the mode a plain open would
    ::umask(mask);
    ::fchmod(fd, 0666 & ~mask);
    std::size_t done = 0;
    while (done < bytes.size()) {
      const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) fail(fd, "write");
      done += static_cast<std::size_t>(n);
    }
    if (::fsync(fd) != 0) fail(fd, "fsync");
    if (::close(fd) != 0) fail(-1, "close");
  }
  StagedFile(const StagedFile&) = delete;
  StagedFile& operator=(const StagedFile&) = delete;
  ~StagedFile() {
    if (!temp_.empty()) ::unlink(temp_.c_str());
  }

  // Renames the temporary over the target and fsyncs the directory.
  void commit() {
    if (::rename(temp_.c_str(), target_.c_str()) != 0)
      throw std::runtime_error("cannot rename " + temp_ + " to " + target_.string() + ": " + std::strerror(errno));
    temp_.clear();
    const auto dir = target_.has_parent_path() ? target_.parent_path() : std::filesystem::path(".");
    const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
    if (dfd >= 0) {
      ::fsync(dfd);
      ::close(dfd);
    }
  }

 private:
  [[noreturn]] void fail(int fd, const char* what) {
    const std::string reason = std::strerror(errno);
    if (fd >= 0) ::close(fd);
    throw std::runtime_error(std::string(what) + " failed for " + target_.string() + ": " + reason);
  }
  std::filesystem::path target_;
  std::string temp_;
};

inline void write_file_atomic(const std::filesystem::path& target, const std::string& bytes) {
  StagedFile f(target, bytes);
  f.commit();
}

// Refuses, before any work is done, an output file that could not be written at the end: a
// directory, a missing or unwritable parent directory.
inline void require_writable_file(const std::string& name, const std::filesystem::path& path) {
  namespace fs = std::filesystem;
  if (path.empty()) throw ParameterError(name, "\"\"", "a file path");
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw ParameterError(name, path.string(), "a file path (this is a directory)");
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  if (!fs::is_directory(dir, ec)) throw ParameterError(name, path.string(), "a file in an existing directory");
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    throw ParameterError(name, path.string(), "a file in a writable directory");
}

}  // namespace stickslip
