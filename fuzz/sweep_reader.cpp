// libFuzzer target: the sweep file reader (ensemble/sweep_plan.hpp). The input is the text of a
// sweep file. Bad input may only be refused with a parameter_error whose message is one line (no
// control character) and names the file; an accepted file must give at most max_sweep_runs runs,
// each of a known program, with scalar options whose names are option names, a positive cost, a
// unique name made of letters, digits and `_.+-`, and flags `--name=value` that the programs'
// option reader takes apart again into the same names. Anything else aborts, which libFuzzer
// reports with the input that did it.
#include "rockdem/ensemble/sweep_plan.hpp"

#include <algorithm>
#include <cctype>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <string>
#include <string_view>

namespace {

namespace ens = rockdem::ensemble;

[[noreturn]] void fail(const char* what, std::string_view detail = {}) {
  std::fprintf(stderr, "sweep_reader: %s: %.*s\n", what, static_cast<int>(detail.size()),
               detail.data());
  std::abort();
}

bool name_char(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '+' ||
         c == '-';
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  std::vector<ens::sweep_run> runs;
  try {
    runs = ens::parse_sweep(text, "fuzz.json");
  } catch (const rockdem::parameter_error& e) {
    const std::string_view msg = e.what();
    for (const char c : msg)
      if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) fail("message not on one line", msg);
    if (!msg.starts_with("fuzz.json")) fail("message does not name the file", msg);
    return 0;
  }
  if (runs.empty() || runs.size() > ens::max_sweep_runs) fail("run count out of range");
  std::set<std::string> names;
  for (const ens::sweep_run& r : runs) {
    if (std::find(ens::sweep_programs.begin(), ens::sweep_programs.end(), r.program) ==
        ens::sweep_programs.end())
      fail("unknown program accepted", r.program);
    if (!(r.cost > 0)) fail("cost not positive", r.name);
    if (r.name.empty() || !std::all_of(r.name.begin(), r.name.end(), name_char))
      fail("bad run name", r.name);
    if (!names.insert(r.name).second) fail("two runs with one name", r.name);
    const auto flags = ens::run_flags(r);
    if (flags.size() != r.options.size()) fail("a flag per option");
    std::size_t k = 0;
    for (const auto& [key, value] : r.options.items()) {
      if (!(value.is_number() || value.is_string())) fail("option not a scalar", key);
      const std::string& f = flags[k++];
      const auto eq = f.find('=');
      if (!f.starts_with("--") || eq == std::string::npos || f.substr(2, eq - 2) != key)
        fail("flag does not give the option's name", f);
      if (eq + 1 == f.size()) fail("flag without a value", f);
    }
  }
  return 0;
}
