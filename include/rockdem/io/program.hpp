#pragma once
/// @file
/// @brief What every example program does the same way: its output directory, and the mapping
/// of errors to one-line messages and exit codes (2: bad input; 1: a run or file failed).

#include "rockdem/core/error.hpp"

#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>

namespace rockdem::io {

/// @brief Create `dir` (and its parents) or throw io_error naming the --out flag.
inline std::filesystem::path make_output_directory(const std::string& dir) {
  const std::filesystem::path out(dir);
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec || !std::filesystem::is_directory(out))
    throw io_error("--out " + dir + ": cannot create the directory (" +
                   (ec ? ec.message() : std::string("not a directory")) + ")");
  return out;
}

/// @brief Run `body()` (which returns the exit code), turning exceptions into one line on stderr:
/// parameter_error exits with 2, anything else with 1.
template <class Body>
int guarded_main(const char* program, Body&& body) {
  try {
    return body();
  } catch (const parameter_error& e) {
    std::fprintf(stderr, "%s: error: %s\n", program, e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "\n%s: error: %s\n", program, e.what());
    return 1;
  }
}

}  // namespace rockdem::io
