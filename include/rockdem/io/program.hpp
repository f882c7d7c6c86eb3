#pragma once
/// @file
/// @brief What every example program does the same way: its output directory, and the mapping
/// of errors to one-line messages and exit codes (2: bad input; 1: a run or file failed).

#include "rockdem/core/error.hpp"
#include "rockdem/io/options.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

namespace rockdem::io {

/// @brief Create `dir` (and its parents) and check that a file can be created in it, before
/// any work is done: a run must not find out at its end that it cannot save its results. A
/// path under a regular file, a read-only directory (for a user that permissions bind) or a
/// read-only file system is refused with a parameter_error naming the --out flag, and the
/// directories this call created are removed again.
inline std::filesystem::path make_output_directory(const std::string& dir) {
  namespace fs = std::filesystem;
  fs::path out(dir);  // not const: returned by move
  const auto fail = [&](const std::string& why) {
    throw parameter_error("--out " + detail::printable(dir) + ": " + why);
  };
  if (dir.empty()) fail("empty path");
  std::vector<fs::path> created;  // the levels that do not exist yet, deepest first
  std::error_code ec;
  for (fs::path p = out; !p.empty() && !fs::exists(fs::symlink_status(p, ec));
       p = p.parent_path()) {
    created.push_back(p);
    if (p == p.parent_path()) break;
  }
  const auto undo = [&] {
    for (const fs::path& p : created) fs::remove(p, ec);  // only empty directories go
  };
  fs::create_directories(out, ec);
  if (ec || !fs::is_directory(out)) {
    const std::string why = ec ? ec.message() : std::string("not a directory");
    undo();
    fail("cannot create the directory (" + why + ")");
  }
  const std::string probe = (out / (".rockdem-write-test-" + std::to_string(::getpid()))).string();
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0) {
    const int err = errno;
    undo();
    fail("cannot write into the directory (" + std::system_category().message(err) + ")");
  }
  ::close(fd);
  ::unlink(probe.c_str());
  return out;
}

/// @brief Check, without creating anything, that make_output_directory(`dir`) can succeed: the
/// deepest existing level of `dir` is a directory this process may write into. For a program
/// that must refuse bad input before it makes its output directory (a sweep checks its runs
/// first) and still name a bad --out first. The same messages as make_output_directory.
inline void check_output_directory(const std::string& dir) {
  namespace fs = std::filesystem;
  const auto fail = [&](const std::string& why) {
    throw parameter_error("--out " + detail::printable(dir) + ": " + why);
  };
  if (dir.empty()) fail("empty path");
  std::error_code ec;
  fs::path p = fs::absolute(fs::path(dir), ec);
  if (ec) fail("cannot create the directory (" + ec.message() + ")");
  while (!fs::exists(fs::symlink_status(p, ec)) && p != p.parent_path()) p = p.parent_path();
  if (!fs::is_directory(p, ec))
    fail(p == fs::absolute(fs::path(dir), ec) ? std::string("not a directory")
                                              : std::string("cannot create the directory (") +
                                                    std::system_category().message(ENOTDIR) + ")");
  if (::access(p.c_str(), W_OK | X_OK) != 0) {
    const int err = errno;
    fail("cannot write into the directory (" + std::system_category().message(err) + ")");
  }
}

/// @brief Run `body()` (which returns the exit code), turning exceptions into one line on stderr
/// (control characters in the message, say from a file name, escaped): parameter_error, bad
/// input found before any work, exits with 2 on a line of its own; anything else exits with 1,
/// after a newline that ends a progress line the run may have left open.
template <class Body>
int guarded_main(const char* program, Body&& body) {
  try {
    return body();
  } catch (const parameter_error& e) {
    std::fprintf(stderr, "%s: error: %s\n", program, detail::printable(e.what()).c_str());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "\n%s: error: %s\n", program, detail::printable(e.what()).c_str());
    return 1;
  }
}

}  // namespace rockdem::io
