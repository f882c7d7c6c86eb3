#pragma once
/// @file
/// @brief Run a program as a child process (POSIX, Linux), its standard output and error into one
/// log file, and wait for it: how a sweep runs each of its runs, so that a run that crashes or
/// exits non-zero is one failed run, not a failed sweep. The child is killed when the thread
/// that started it dies (PR_SET_PDEATHSIG), so that a killed sweep leaves no run going on.

#include "rockdem/core/error.hpp"

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

namespace rockdem::ensemble {

/// @brief How a child ended: its exit status, or the signal that killed it.
struct child_status {
  int exit_code = -1;  ///< 0..255 when it exited; -1 when a signal ended it
  int signal = 0;      ///< the signal, when one ended it
  bool ok() const { return exit_code == 0; }
  /// @brief "exit status 3", "killed by signal 9 (Killed)".
  std::string describe() const {
    if (signal != 0)
      return "killed by signal " + std::to_string(signal) + " (" + strsignal(signal) + ")";
    return "exit status " + std::to_string(exit_code);
  }
};

/// @brief Run `program` with `args` (argv[1..]), in the current directory, its stdout and stderr
/// appended to `log` (created, mode 0644), stdin from /dev/null; wait for it.
/// @throws io_error when the log cannot be opened or the process cannot start (the message
/// names the program; an exec failure is reported the same way, by exit status 127 and a line
/// in the log).
inline child_status run_child(const std::filesystem::path& program,
                              const std::vector<std::string>& args,
                              const std::filesystem::path& log) {
  const std::string prog = program.string();
  std::vector<std::string> storage;
  storage.reserve(args.size() + 1);
  storage.push_back(prog);
  for (const std::string& a : args) storage.push_back(a);
  std::vector<char*> argv;
  argv.reserve(storage.size() + 1);
  for (std::string& s : storage) argv.push_back(s.data());
  argv.push_back(nullptr);

  const int out = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (out < 0) throw io_error("cannot open " + log.string() + ": " + std::strerror(errno));
  const int in = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int err = errno;
    ::close(out);
    if (in >= 0) ::close(in);
    throw io_error("cannot start " + prog + ": " + std::strerror(err));
  }
  if (pid == 0) {  // the child: async-signal-safe calls only, until exec
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);  // the parent died before the line above
    if (in >= 0) ::dup2(in, STDIN_FILENO);
    ::dup2(out, STDOUT_FILENO);
    ::dup2(out, STDERR_FILENO);
    ::execv(argv[0], argv.data());
    static constexpr char msg[] = "sweep: cannot execute the program\n";
    [[maybe_unused]] const ssize_t w = ::write(STDERR_FILENO, msg, sizeof msg - 1);
    ::_exit(127);
  }
  ::close(out);
  if (in >= 0) ::close(in);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) throw io_error("waitpid for " + prog + ": " + std::strerror(errno));
  child_status s;
  if (WIFEXITED(status)) s.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) s.signal = WTERMSIG(status);
  return s;
}

}  // namespace rockdem::ensemble
