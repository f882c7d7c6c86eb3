// libFuzzer target: the example programs' input readers (io/options.hpp). The first byte picks
// what the rest is fed to:
//   0  parse_json_object: a flat JSON object, which, when accepted, must come out of io::json
//      (json_text, compact and indented) and back in as the same object (keys, order, strings,
//      and doubles bit for bit);
//   1  options::apply_config: a config file for a table of every kind of parameter;
//   2  options::parse: a command line, arguments separated by NUL bytes (--config excluded: it
//      would read files of this machine); with --check the parameters read must be in range too.
// Bad input may only be refused with a parameter_error whose message is one line (no control
// character) and names the source; an accepted config or command line must leave every
// parameter inside its range. Anything else (another exception, a crash, a sanitizer report, a
// parameter out of range) aborts, which libFuzzer reports with the input that did it.
#include "rockdem/io/json.hpp"
#include "rockdem/io/options.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <sstream>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace {

namespace io = rockdem::io;

[[noreturn]] void fail(const char* what, std::string_view detail = {}) {
  std::fprintf(stderr, "config_reader: %s: %.*s\n", what, static_cast<int>(detail.size()),
               detail.data());
  std::abort();
}

void check_message(std::string_view msg, std::string_view prefix) {
  if (msg.empty()) fail("empty message");
  for (const char c : msg)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) fail("message not on one line", msg);
  if (!msg.starts_with(prefix)) fail("message does not name the source", msg);
}

bool same(const io::json_value& a, const io::json_value& b) {
  if (a.index() != b.index()) return false;
  if (const double* x = std::get_if<double>(&a)) {
    const double y = std::get<double>(b);
    return std::memcmp(x, &y, sizeof y) == 0;
  }
  return a == b;
}

void json_round_trip(std::string_view text) {
  io::json_object o;
  try {
    o = io::parse_json_object(text, "fuzz.json");
  } catch (const rockdem::parameter_error& e) {
    check_message(e.what(), "fuzz.json:");
    return;
  }
  for (const auto& [k, v] : o)
    if (const double* d = std::get_if<double>(&v); d && !std::isfinite(*d))
      fail("a non-finite number was accepted", k);
  io::json j = io::json::object();
  for (const auto& m : o) std::visit([&](const auto& x) { j[m.first] = x; }, m.second);
  for (const int indent : {0, 2}) {
    const std::string text = io::json_text(j, indent);
    io::json_object back;
    try {
      back = io::parse_json_object(text, "written");
    } catch (const rockdem::parameter_error& e) {
      fail("json_text's output is refused", e.what());
    }
    if (back.size() != o.size()) fail("round trip changed the key count", text);
    for (std::size_t i = 0; i < o.size(); ++i)
      if (back[i].first != o[i].first || !same(back[i].second, o[i].second))
        fail("round trip changed a member", o[i].first);
  }
}

/// One parameter of each kind, with the ranges the examples use.
struct table {
  double ratio = 0.2, speed = 1.0;
  std::int64_t count = 100, seed = 1;
  std::string out = "out", mode = "axial";
  io::options o{"fuzz", "fuzz table"};
  table() {
    o.real("ratio", ratio, -0.999, 0.499, "closed range")
        .real("speed", speed, 0, 100, "open lower bound", true)
        .integer("count", count, 50, 5'000'000, "integer")
        .integer("seed", seed, 0, std::numeric_limits<std::int64_t>::max(), "full range")
        .text("out", out, "text")
        .choice("mode", mode, {"axial", "radial"}, "choice");
  }
  void check() const {
    if (!(ratio >= -0.999 && ratio <= 0.499)) fail("ratio accepted out of range");
    if (!(speed > 0 && speed <= 100)) fail("speed accepted out of range");
    if (count < 50 || count > 5'000'000) fail("count accepted out of range");
    if (seed < 0) fail("seed accepted out of range");
    if (out.empty()) fail("empty text accepted");
    if (mode != "axial" && mode != "radial") fail("choice accepted out of range", mode);
  }
};

void config(std::string_view text) {
  table t;
  try {
    t.o.apply_config(text, "fuzz.json");
  } catch (const rockdem::parameter_error& e) {
    check_message(e.what(), "fuzz.json");
    return;
  }
  t.check();
}

void command_line(std::string_view text) {
  std::vector<std::string> args{"fuzz"};
  for (std::size_t start = 0; start <= text.size() && args.size() < 64;) {
    const std::size_t end = std::min(text.find('\0', start), text.size());
    args.emplace_back(text.substr(start, end - start));
    if (args.back().starts_with("--config")) return;
    start = end + 1;
  }
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  table t;
  std::ostringstream help;
  try {
    if (!t.o.parse(static_cast<int>(argv.size()), argv.data(), help)) {
      // --check: everything read and checked, nothing printed; --help: the usage.
      if (!t.o.check_only() && help.str().empty()) fail("--help printed nothing");
      if (t.o.check_only() && help.str().empty()) t.check();
      return;
    }
  } catch (const rockdem::parameter_error& e) {
    check_message(e.what(), "");
    return;
  }
  t.check();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string_view text(reinterpret_cast<const char*>(data) + 1, size - 1);
  switch (data[0] % 3) {
    case 0:
      json_round_trip(text);
      break;
    case 1:
      config(text);
      break;
    default:
      command_line(text);
  }
  return 0;
}
