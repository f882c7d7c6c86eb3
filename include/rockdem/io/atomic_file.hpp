#pragma once
/// @file
/// @brief Whole-file reads and crash-safe whole-file writes, for checkpoints and for the
/// examples' CSV and JSON output. POSIX (Linux): the guarantees below rest on rename(2) being
/// atomic within a file system and on fsync(2).

#include "rockdem/core/error.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>

namespace rockdem::io {

namespace detail {

/// @brief `text` with every control character (and DEL) written as an escape (`\n`, `\t`,
/// `\r`, `\xNN`) and backslashes doubled, for quoting input in a one-line message. Bytes >= 0x80
/// pass through, so UTF-8 paths stay readable.
inline std::string printable(std::string_view text) {
  static constexpr char hex[] = "0123456789abcdef";
  std::string out;
  out.reserve(text.size());
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '\\') {
      out += "\\\\";
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c < 0x20 || c == 0x7f) {
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    } else {
      out += ch;
    }
  }
  return out;
}

[[noreturn]] inline void throw_errno(std::string_view verb, const std::filesystem::path& path,
                                     std::string_view step, int err) {
  // system_category().message is strerror_r underneath: safe from several threads at once.
  std::string msg = std::string(verb) + " " + path.string() + ": ";
  if (!step.empty()) msg += std::string(step) + ": ";
  throw io_error(msg + std::system_category().message(err));
}

/// @brief Closes a descriptor on scope exit unless released; close errors after a write are
/// checked by hand, since only there do they mean lost data.
struct fd_guard {
  int fd = -1;
  ~fd_guard() {
    if (fd >= 0) ::close(fd);
  }
  int release() { return std::exchange(fd, -1); }
};

inline int open_retrying(const char* name, int flags, mode_t mode = 0) {
  int fd;
  do fd = ::open(name, flags, mode);
  while (fd < 0 && errno == EINTR);
  return fd;
}

inline bool fsync_retrying(int fd) {
  int rc;
  do rc = ::fsync(fd);
  while (rc != 0 && errno == EINTR);
  return rc == 0;
}

}  // namespace detail

/// @brief Replace `path` with exactly `bytes`, so that a reader (or the file system after a
/// crash) sees either the old file whole or the new one whole, never a mixture or a prefix.
///
/// The bytes go to `path` + ".tmp-<pid>-<counter>" in the same directory (rename is atomic only
/// within one file system; the pid and a process-wide counter keep concurrent writers, threads
/// or processes, off each other's temporaries), are fsync'ed, and the temporary is renamed over
/// `path`; the directory is then fsync'ed so that the rename itself survives a power cut.
/// The new file has mode 0666 less the umask: the old file's permissions are not carried over.
/// If `path` is a symbolic link, the link itself is replaced.
/// @throws io_error naming `path`, the step that failed and the system's error text; the
/// temporary is removed first and `path` is left as it was (unless only the final directory
/// sync failed: the new file is then in place, but its rename may not survive a power cut).
inline void write_file_atomically(const std::filesystem::path& path, std::string_view bytes) {
  static std::atomic<std::uint64_t> counter{0};
  const std::string prefix = path.string() + ".tmp-" + std::to_string(::getpid()) + "-";
  std::string tmp;
  detail::fd_guard out;
  // O_EXCL refuses a stale temporary of a crashed process that had our pid; take the next name.
  for (int attempt = 0; attempt < 100 && out.fd < 0; ++attempt) {
    tmp = prefix + std::to_string(counter.fetch_add(1, std::memory_order_relaxed));
    out.fd = detail::open_retrying(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (out.fd < 0 && errno != EEXIST)
      detail::throw_errno("cannot write", path, "creating the temporary file", errno);
  }
  if (out.fd < 0) detail::throw_errno("cannot write", path, "creating the temporary file", EEXIST);

  const auto fail = [&](std::string_view step, int err) {
    if (out.fd >= 0) ::close(out.release());
    ::unlink(tmp.c_str());
    detail::throw_errno("cannot write", path, step, err);
  };

  const char* p = bytes.data();
  std::size_t left = bytes.size();
  while (left > 0) {
    // Linux moves at most 0x7ffff000 bytes per call; a short write is not an error.
    const ssize_t n = ::write(out.fd, p, left < (std::size_t{1} << 30) ? left : (1u << 30));
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("writing", errno);
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  if (!detail::fsync_retrying(out.fd)) fail("flushing to disk", errno);
  // NFS and some FUSE file systems report a failed write-back only at close.
  if (::close(out.release()) != 0) fail("closing", errno);
  if (::rename(tmp.c_str(), path.c_str()) != 0) fail("renaming the temporary file", errno);

  // From here the new file is in place; what remains only makes the rename durable. A directory
  // we may write but not read (mode -wx) cannot be opened to sync, and a file system may not
  // sync directories at all (EINVAL, some FUSE mounts): neither is worth failing a write over.
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : ".";
  detail::fd_guard d{detail::open_retrying(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC)};
  if (d.fd < 0) {
    if (errno == EACCES) return;
    detail::throw_errno("cannot write", path, "opening its directory to sync", errno);
  }
  if (!detail::fsync_retrying(d.fd) && errno != EINVAL)
    detail::throw_errno("cannot write", path, "syncing its directory", errno);
}

/// @brief The whole content of `path`, which may hold at most `max_bytes` bytes.
/// @throws io_error naming `path` and the system's error text when it is missing, unreadable or
/// a directory, and when it holds more than `max_bytes` (then read no further than that, so that
/// a device such as /dev/zero is refused rather than read forever).
inline std::string read_file(const std::filesystem::path& path,
                             std::size_t max_bytes = static_cast<std::size_t>(-1)) {
  detail::fd_guard in{detail::open_retrying(path.c_str(), O_RDONLY | O_CLOEXEC)};
  if (in.fd < 0) detail::throw_errno("cannot read", path, "", errno);
  struct stat info {};
  if (::fstat(in.fd, &info) != 0) detail::throw_errno("cannot read", path, "", errno);
  if (S_ISDIR(info.st_mode)) detail::throw_errno("cannot read", path, "", EISDIR);
  const auto too_large = [&] {
    throw io_error("cannot read " + path.string() + ": larger than " + std::to_string(max_bytes) +
                   " bytes");
  };
  if (S_ISREG(info.st_mode) && static_cast<std::uintmax_t>(info.st_size) > max_bytes) too_large();

  // st_size is only a hint (pipes and /proc report 0, a file may grow while read): read to EOF.
  std::string out;
  out.resize(S_ISREG(info.st_mode) && info.st_size > 0 ? static_cast<std::size_t>(info.st_size) + 1
                                                       : std::size_t{1} << 16);
  std::size_t have = 0;
  for (;;) {
    if (have == out.size()) out.resize(2 * out.size());
    const ssize_t n = ::read(in.fd, out.data() + have, out.size() - have);
    if (n < 0) {
      if (errno == EINTR) continue;
      detail::throw_errno("cannot read", path, "", errno);
    }
    if (n == 0) break;
    have += static_cast<std::size_t>(n);
    if (have > max_bytes) too_large();
  }
  out.resize(have);
  return out;
}

}  // namespace rockdem::io
