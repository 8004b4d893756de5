#pragma once
// The one way stickslip writes an output: whole or not at all, and durable once it returns.
//
// A file: written to a temporary of a unique name in the target's directory (O_EXCL, pid and
// random bits: concurrent writers never share it), fsync'ed, renamed over the target, and the
// directory fsync'ed. rename(2) replaces the target atomically: a reader sees the old file or the
// new one, never a mix; a kill leaves at most the temporary `.NAME.tmp-PID-XXXX`.
//
// A directory of files (a run's outputs): filled as a temporary sibling `DIR.tmp-PID-XXXX`, every
// file and the directory fsync'ed, then put in place by commit_directory (see there for what is
// atomic). remove_stray_temporaries deletes the temporaries a killed writer left.
#include <fmt/format.h>
#include <fcntl.h>
#include <stdio.h>  // renameat2, RENAME_EXCHANGE (glibc >= 2.28)
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "common/parameter_error.hpp"

namespace stickslip::files {

namespace fs = std::filesystem;

namespace detail {

inline std::runtime_error os_error(const std::string& what, const fs::path& p, int err) {
  return std::runtime_error(what + " " + p.string() + ": " + std::strerror(err));
}

// "-PID-XXXXXXXX": unique among live processes (pid) and among one process's calls (random; one
// generator per thread, since the sweep writes several run directories from concurrent threads).
inline std::string unique_suffix() {
  thread_local std::mt19937_64 bits{std::random_device{}() ^ (static_cast<std::uint64_t>(::getpid()) << 32)};
  return fmt::format("-{}-{:08x}", static_cast<long>(::getpid()), bits() & 0xffffffffULL);
}

inline fs::path directory_of(const fs::path& p) { return p.parent_path().empty() ? fs::path(".") : p.parent_path(); }

inline void write_all(int fd, std::string_view bytes, const fs::path& p) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t w = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (w < 0) {
      if (errno == EINTR) continue;
      throw os_error("cannot write", p, errno);
    }
    done += static_cast<std::size_t>(w);
  }
}

}  // namespace detail

// fsync of a file or a directory (a directory's fsync makes the names in it durable).
inline void sync_path(const fs::path& p) {
  const int fd = ::open(p.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw detail::os_error("cannot open", p, errno);
  const int rc = ::fsync(fd), err = errno;
  ::close(fd);
  // Some file systems refuse fsync on a directory (EINVAL): nothing more can be done there.
  if (rc != 0 && !(err == EINVAL && fs::is_directory(p))) throw detail::os_error("cannot sync", p, err);
}

// Writes `bytes` to `target` atomically and durably (see the top of this file).
inline void write_file_atomic(const fs::path& target, std::string_view bytes) {
  if (fs::is_directory(target)) throw std::runtime_error("cannot write " + target.string() + ": it is a directory");
  const fs::path dir = detail::directory_of(target);
  const fs::path tmp = dir / fmt::format(".{}.tmp{}", target.filename().string(), detail::unique_suffix());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) throw detail::os_error("cannot write", tmp, errno);
  try {
    detail::write_all(fd, bytes, tmp);
    if (::fsync(fd) != 0) throw detail::os_error("cannot sync", tmp, errno);
  } catch (...) {
    ::close(fd);
    ::unlink(tmp.c_str());
    throw;
  }
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    throw detail::os_error("cannot write", tmp, err);
  }
  if (std::rename(tmp.c_str(), target.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    throw detail::os_error("cannot rename " + tmp.string() + " to", target, err);
  }
  sync_path(dir);
}

// The same, with the contents produced by `fill` (a stream error is a failure: nothing written).
inline void write_file_atomic(const fs::path& target, const std::function<void(std::ostream&)>& fill) {
  std::ostringstream out;
  fill(out);
  if (!out) throw std::runtime_error("cannot write " + target.string() + ": formatting failed");
  write_file_atomic(target, out.view());
}

inline std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in || fs::is_directory(path)) throw std::runtime_error("cannot read " + path.string());
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A fresh, empty temporary directory beside `target`: `target.tmp-PID-XXXXXXXX`.
inline fs::path make_staging_directory(const fs::path& target) {
  for (int attempt = 0; attempt < 100; ++attempt) {
    fs::path tmp = target;
    tmp += ".tmp" + detail::unique_suffix();
    if (::mkdir(tmp.c_str(), 0755) == 0) return tmp;
    if (errno != EEXIST) throw detail::os_error("cannot create", tmp, errno);
  }
  throw std::runtime_error("cannot create a temporary directory beside " + target.string());
}

// Puts the complete directory `staged` (every file in it already written) at `target`.
//   - Every file in `staged`, then `staged` itself, is fsync'ed first: what is renamed is durable.
//   - `target` absent: rename(2), atomic: `target` does not exist, then exists complete.
//   - `target` present: renameat2(RENAME_EXCHANGE) swaps the two names in one atomic step (Linux
//     >= 3.15 on ext4, xfs, btrfs, tmpfs...), so `target` is at every instant the complete old or
//     the complete new directory; the old one, now under the staged name, is then removed. Where
//     the file system refuses the exchange (EINVAL/ENOSYS), the fallback is NOT atomic: the old
//     directory is renamed aside to `target.old-PID-XXXX`, the new one renamed in, the old one
//     removed; between the two renames `target` is missing (both complete copies exist under the
//     temporary names).
//   - The parent directory is fsync'ed after the rename: the new name is durable when this returns.
// A kill at any moment leaves `target` complete (old or new) plus at most one temporary sibling,
// which remove_stray_temporaries deletes (except in the fallback's window described above).
inline void commit_directory(const fs::path& staged, const fs::path& target) {
  for (const auto& e : fs::directory_iterator(staged))
    if (e.is_regular_file()) sync_path(e.path());
  sync_path(staged);
  const fs::path parent = detail::directory_of(target);
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(target))) {
    if (std::rename(staged.c_str(), target.c_str()) != 0)
      throw detail::os_error("cannot rename " + staged.string() + " to", target, errno);
    sync_path(parent);
    return;
  }
  if (::renameat2(AT_FDCWD, staged.c_str(), AT_FDCWD, target.c_str(), RENAME_EXCHANGE) == 0) {
    sync_path(parent);
    fs::remove_all(staged, ec);  // the old contents, now under the staged name
    return;
  }
  if (errno != EINVAL && errno != ENOSYS)
    throw detail::os_error("cannot exchange " + staged.string() + " with", target, errno);
  fs::path aside = target;
  aside += ".old" + detail::unique_suffix();
  if (std::rename(target.c_str(), aside.c_str()) != 0) throw detail::os_error("cannot move aside", target, errno);
  if (std::rename(staged.c_str(), target.c_str()) != 0) {
    const int err = errno;
    std::rename(aside.c_str(), target.c_str());
    throw detail::os_error("cannot rename " + staged.string() + " to", target, err);
  }
  sync_path(parent);
  fs::remove_all(aside, ec);
}

// Deletes the siblings `target.tmp-*` and `target.old-*` that a killed writer of `target` left;
// if `target` itself is missing and a `target.old-*` exists (a kill inside the non-atomic
// fallback of commit_directory), that complete old directory is renamed back first.
// Call it only while holding the lock of `target` (no live writer then owns them).
inline void remove_stray_temporaries(const fs::path& target) {
  const fs::path parent = detail::directory_of(target);
  const std::string name = target.filename().string();
  std::error_code ec;
  if (!fs::is_directory(parent, ec)) return;
  bool target_exists = fs::exists(fs::symlink_status(target));
  std::vector<fs::path> stray;
  for (const auto& e : fs::directory_iterator(parent, ec)) {
    const std::string n = e.path().filename().string();
    if (n.rfind(name + ".old-", 0) == 0 && !target_exists && std::rename(e.path().c_str(), target.c_str()) == 0) {
      target_exists = true;
      continue;
    }
    if (n.rfind(name + ".tmp-", 0) == 0 || n.rfind(name + ".old-", 0) == 0) stray.push_back(e.path());
  }
  for (const auto& p : stray) fs::remove_all(p, ec);
}

// An exclusive advisory lock (flock) on the file `path` (created if missing), held until the
// object is destroyed or the process exits — a killed process never leaves a stale lock. The file
// stays unless the holder removes it (release_and_remove); a lock is only taken on the file that
// is at `path` once locked (else retried), so a process that opened a file removed meanwhile
// never shares the lock with one that locked the new file.
class FileLock {
 public:
  FileLock() = default;
  // False if another process holds it (then nothing is held); throws if the file cannot be opened.
  bool try_lock(const fs::path& path) {
    release();
    for (;;) {
      fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
      if (fd_ < 0) throw detail::os_error("cannot open the lock file", path, errno);
      if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
        const int err = errno;
        ::close(fd_);
        fd_ = -1;
        if (err == EWOULDBLOCK) return false;
        throw detail::os_error("cannot lock", path, err);
      }
      struct stat held {
      }, now{};
      if (::fstat(fd_, &held) == 0 && ::stat(path.c_str(), &now) == 0 && held.st_dev == now.st_dev &&
          held.st_ino == now.st_ino) {
        path_ = path;
        return true;
      }
      release();  // removed by its holder between our open and flock: lock the file there now
    }
  }
  // Removes the lock file while it is held, then releases it (a run that leaves nothing behind).
  void release_and_remove() {
    if (fd_ >= 0) ::unlink(path_.c_str());
    release();
  }
  void release() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;
  FileLock(FileLock&& o) noexcept : fd_(o.fd_), path_(std::move(o.path_)) { o.fd_ = -1; }
  FileLock& operator=(FileLock&& o) noexcept {
    if (this != &o) {
      release();
      fd_ = o.fd_;
      path_ = std::move(o.path_);
      o.fd_ = -1;
    }
    return *this;
  }
  ~FileLock() { release(); }

 private:
  int fd_ = -1;
  fs::path path_;
};

// A file written now and put in place later: the bytes go to a unique temporary beside the target
// and are fsync'ed at construction; commit() renames it over the target and fsyncs the directory.
// Several staged files written first and committed together leave either none or all of them
// (up to a crash between the renames). A StagedFile destroyed uncommitted removes its temporary.
class StagedFile {
 public:
  StagedFile(const fs::path& target, std::string_view bytes)
      : target_(target),
        temp_(detail::directory_of(target) / ("." + target.filename().string() + ".tmp" + detail::unique_suffix())) {
    if (fs::is_directory(target)) throw std::runtime_error("cannot write " + target.string() + ": it is a directory");
    const int fd = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd < 0) throw detail::os_error("cannot write", temp_, errno);
    try {
      detail::write_all(fd, bytes, temp_);
    } catch (...) {
      ::close(fd);
      ::unlink(temp_.c_str());
      throw;
    }
    const int rc = ::fsync(fd), err = errno;
    if (::close(fd) != 0 || rc != 0) {
      ::unlink(temp_.c_str());
      throw detail::os_error("cannot sync", temp_, rc != 0 ? err : errno);
    }
  }
  StagedFile(const StagedFile&) = delete;
  StagedFile& operator=(const StagedFile&) = delete;
  ~StagedFile() {
    if (!temp_.empty()) ::unlink(temp_.c_str());
  }
  void commit() {
    if (std::rename(temp_.c_str(), target_.c_str()) != 0) throw detail::os_error("cannot rename", temp_, errno);
    temp_.clear();
    sync_path(detail::directory_of(target_));
  }

 private:
  fs::path target_, temp_;
};

// Refuses, before any work is done, an output file that could not be written at the end: a
// directory, a missing or unwritable parent directory.
inline void require_writable_file(const std::string& name, const fs::path& path) {
  if (path.empty()) throw ParameterError(name, "\"\"", "a file path");
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw ParameterError(name, path.string(), "a file path (this is a directory)");
  const fs::path dir = detail::directory_of(path);
  if (!fs::is_directory(dir, ec)) throw ParameterError(name, path.string(), "a file in an existing directory");
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    throw ParameterError(name, path.string(), "a file in a writable directory");
}

// Refuses, before any work is done, a directory path that create_directories could not make: one
// with an existing file (not a directory) on the way, e.g. FILE/sub. `shown`: the value the message
// names (default: path), e.g. the file to be written in that directory.
inline void require_creatable_directory(const std::string& name, const fs::path& path, std::string shown = {}) {
  if (shown.empty()) shown = path.string();
  std::error_code ec;
  for (fs::path p = path; !p.empty(); p = p.parent_path()) {
    if (fs::exists(fs::symlink_status(p, ec)) && !fs::is_directory(p, ec))
      throw ParameterError(name, shown,
                           "a path whose directories can be made (" + p.string() + " exists and is not a directory)");
    if (p == p.parent_path()) break;
  }
}

}  // namespace stickslip::files

namespace stickslip {
using files::require_creatable_directory;
using files::require_writable_file;
using files::StagedFile;
}  // namespace stickslip
