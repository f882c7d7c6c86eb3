// Tests of the example programs' input readers (io/options.hpp, io/program.hpp) with hand-made
// bad input: every malformed, truncated or empty flat-JSON config, every unknown, valueless,
// non-numeric, non-finite, unrepresentable or out-of-range flag, and every output directory
// that cannot be written is refused with a parameter_error of one line that names the flag, key
// or file (and, for a number, the allowed range); integers are read exactly up to 2^63 - 1; the
// values that are accepted land in the table exactly and inside their ranges; nothing is left
// on disk by a refused output directory.
#include "rockdem/io/options.hpp"

#include "rockdem/io/program.hpp"

#include <doctest/doctest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace {

namespace fs = std::filesystem;
using rockdem::io_error;
using rockdem::parameter_error;
namespace io = rockdem::io;

bool contains(std::string_view text, std::string_view part) {
  return text.find(part) != std::string_view::npos;
}

/// The message of the parameter_error `action` throws; any other outcome fails the test.
std::string refusal(const auto& action) {
  try {
    action();
  } catch (const parameter_error& e) {
    return e.what();
  }
  FAIL("no parameter_error");
  return {};
}

/// One line: no control character at all (an escaped one reads as backslash + letter).
bool one_line(std::string_view msg) {
  return !msg.empty() && std::none_of(msg.begin(), msg.end(), [](char c) {
    return static_cast<unsigned char>(c) < 0x20 || c == 0x7f;
  });
}

void check_message(const std::string& msg, std::initializer_list<std::string_view> words) {
  INFO(msg);
  CHECK(one_line(msg));
  for (const std::string_view w : words) CHECK(contains(msg, w));
}

/// A table with one entry of each kind; the defaults are inside the ranges.
struct table {
  double ratio = 0.2, speed = 1.0;
  std::int64_t count = 100, seed = 1;
  std::string out = "out", mode = "a";
  io::options o{"prog", "a test table"};
  table() {
    o.real("ratio", ratio, -0.5, 0.5, "a closed range")
        .real("speed", speed, 0, 10, "an open lower bound", true)
        .integer("count", count, 50, 5'000'000, "an integer")
        .integer("seed", seed, 0, std::numeric_limits<std::int64_t>::max(), "the full range")
        .text("out", out, "a text")
        .choice("mode", mode, {"a", "b"}, "a choice");
  }
  /// Parse argv (program name first); true unless --help.
  bool parse(std::vector<std::string> args) {
    args.insert(args.begin(), "prog");
    std::vector<const char*> argv;
    for (const auto& a : args) argv.push_back(a.c_str());
    std::ostringstream help;
    return o.parse(static_cast<int>(argv.size()), argv.data(), help);
  }
  std::string refused(std::vector<std::string> args) {
    return refusal([&] { parse(std::move(args)); });
  }
};

struct scratch_dir {
  fs::path path;
  explicit scratch_dir(const std::string& name)
      : path(fs::temp_directory_path() / ("rockdem-" + name + "-" + std::to_string(::getpid()))) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~scratch_dir() {
    std::error_code ec;
    for (const auto& e : fs::recursive_directory_iterator(path, ec))
      fs::permissions(e.path(), fs::perms::owner_all, fs::perm_options::add, ec);
    fs::remove_all(path, ec);
  }
  fs::path file(const std::string& name, std::string_view bytes) const {
    io::write_file_atomically(path / name, bytes);
    return path / name;
  }
  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const auto& e : fs::recursive_directory_iterator(path))
      out.push_back(fs::relative(e.path(), path).string());
    std::sort(out.begin(), out.end());
    return out;
  }
};

}  // namespace

TEST_CASE("parse_json_object: flat objects in file order, every JSON number form") {
  const io::json_object o = io::parse_json_object(
      " {\"a\": 1, \"b\" :-2.5e-3,\n\"c\":\"x\\\"y\\\\z\\/\\n\\t\\r\\b\\f\", \"d\": true, \"e\": "
      "false,"
      "\"f\": 1E+2, \"g\": -0}\n");
  REQUIRE(o.size() == 7);
  CHECK(o[0].first == "a");
  CHECK(std::get<double>(o[0].second) == 1.0);
  CHECK(std::get<double>(o[1].second) == -2.5e-3);
  CHECK(std::get<std::string>(o[2].second) == "x\"y\\z/\n\t\r\b\f");
  CHECK(std::get<bool>(o[3].second) == true);
  CHECK(std::get<bool>(o[4].second) == false);
  CHECK(std::get<double>(o[5].second) == 100.0);
  CHECK(std::signbit(std::get<double>(o[6].second)));  // -0 stays negative
  // \u escapes (UTF-16 pairs too) come out as UTF-8; integers past 2^53 and 2^64 are read as
  // std::from_chars reads their text, to the nearest double.
  const io::json_object u =
      io::parse_json_object(R"({"s": "\u0041\u00e9\ud83d\ude00", "big": 9007199254740993, "huge": )"
                            R"(18446744073709551617, "tiny": 4.9e-324})");
  REQUIRE(u.size() == 4);
  CHECK(std::get<std::string>(u[0].second) == "A\xc3\xa9\xf0\x9f\x98\x80");
  CHECK(std::get<double>(u[1].second) == 9007199254740992.0);
  CHECK(std::get<double>(u[2].second) == 18446744073709551616.0);
  CHECK(std::get<double>(u[3].second) == std::numeric_limits<double>::denorm_min());
  CHECK(io::parse_json_object("{}").empty());
  CHECK(io::parse_json_object(" \t\r\n{ } \n").empty());
}

TEST_CASE(
    "parse_json_object: every malformed, truncated or empty text is one line naming "
    "the source, the line and the column") {
  struct bad {
    std::string text;
    std::string_view words;
  };
  const std::vector<bad> cases = {
      {"", "cfg.json:1:1: empty config"},
      {" \n\t ", "cfg.json:2:3: empty config"},
      {"{", "cfg.json:1:2: syntax error while parsing object key - unexpected end of input"},
      {"{\"a\"", "unexpected end of input; expected ':'"},
      {"{\"a\":", "cfg.json:1:6: syntax error while parsing value - unexpected end of input"},
      {"{\"a\": 1", "unexpected end of input; expected '}'"},
      {"{\"a\": 1,", "unexpected end of input; expected string literal"},
      {"{\"a\": 1,}", "unexpected '}'; expected string literal"},
      {"{\"a", "invalid string: missing closing quote"},
      {"{\"a\\", "invalid string: forbidden character after backslash"},
      {"[1]", "expected '{', found '['"},
      {"1", "cfg.json:1:1: expected '{', found '1'"},
      {"{\"a\": {\"b\": 1}}", "cfg.json:1:7: nested objects and arrays are not supported"},
      {"{\"a\": [1]}", "nested objects and arrays are not supported"},
      {"{\"a\": nan}", "invalid literal"},
      {"{\"a\": NaN}", "invalid literal"},
      {"{\"a\": Infinity}", "invalid literal"},
      {"{\"a\": -Infinity}", "invalid number; expected digit after '-'"},
      {"{\"a\": null}", "cfg.json:1:7: expected a number, a string, true or false"},
      {"{\"a\": tru}", "invalid literal"},
      {"{\"a\": 1e999}", "cfg.json:1:7: the number 1e999 is beyond the range of a double"},
      {"{\"a\": -1e999}", "the number -1e999 is beyond the range of a double"},
      {"{\"a\": 1e-999}", "cfg.json:1:7: the number 1e-999 is beyond the range of a double"},
      {"{\"a\": 1.2.3}", "invalid literal; last read: '1.2.'"},
      {"{\"a\": -}", "invalid number"},
      {"{\"a\": 1x}", "invalid literal; last read: '1x'; expected '}'"},
      {"{\"a\": 01}", "unexpected number literal; expected '}'"},
      {"{\"a\": \"\\ud800\"}", "surrogate"},  // half of a UTF-16 pair
      {"{\"a\": \"\xff\"}", "ill-formed UTF-8 byte"},
      {"{\"a\": \"tab\there\"}", "control character U+0009 (HT) must be escaped"},
      {std::string("{\"a\": \"nul\0\"}", 13), "control character U+0000 (NUL) must be escaped"},
      {"{\"a\": 1} x", "cfg.json:1:10: unexpected text after the closing brace"},
      {"{\"a\": 1}}", "unexpected text after the closing brace"},
      {"{\"a\": 1, \"a\": 2}", "cfg.json:1:13: key \"a\" appears twice"},
      {"{\"a\": 1, \"b\": 2, \"a\": 3}", "key \"a\" appears twice"},
      {"{a: 1}", "invalid literal; last read: '{a'; expected string literal"},
      {"{'a': 1}", "invalid literal; last read: '{''; expected string literal"},
      {"{\"a\" 1}", "unexpected number literal; expected ':'"},
      {"\xef\xbb\xbf{}", "expected '{', found '\xef'"},  // a UTF-8 byte-order mark
      {std::string("{\x01}", 3), "last read: '{<U+0001>'; expected string literal"},
      {"{\"a\": \x7f}", "last read: '\"a\": \\x7f'"},  // DEL, escaped for the one line
      {"{\n  \"a\": 1,\n  \"b\": x\n}", "cfg.json:3:8: syntax error while parsing value"},
  };
  for (const bad& b : cases) {
    CAPTURE(b.text);
    const std::string msg = refusal([&] { io::parse_json_object(b.text, "cfg.json"); });
    check_message(msg, {"cfg.json:", b.words});
  }
}

TEST_CASE("parse_json_object: a key or source with control characters is quoted escaped") {
  check_message(refusal([] { io::parse_json_object("{\"a\\nb\": 1, \"a\\nb\": 2}", "x"); }),
                {"key \"a\\nb\" appears twice"});
  check_message(refusal([] { io::parse_json_object("{", "dir\nname/cfg.json"); }),
                {"dir\\nname/cfg.json:1:2: syntax error"});
  CHECK(io::detail::printable("a\tb\r\n\x7f\\\x01 \xc3\xa9") ==
        "a\\tb\\r\\n\\x7f\\\\\\x01 \xc3\xa9");
}

TEST_CASE("options: accepted flags land exactly, integers too, and flags override the config") {
  table t;
  CHECK(t.parse({"--ratio", "-0.5", "--speed=1e-300", "--count", "+5000000", "--seed",
                 "9223372036854775807", "--out", "a b", "--mode", "b"}));
  CHECK(t.ratio == -0.5);
  CHECK(t.speed == 1e-300);
  CHECK(t.count == 5'000'000);
  CHECK(t.seed == std::numeric_limits<std::int64_t>::max());  // not 2^63 through a double
  CHECK(t.out == "a b");
  CHECK(t.mode == "b");

  table u;
  CHECK(u.parse({"--count", "1e4", "--seed", "9007199254740993", "--ratio", "0"}));
  CHECK(u.count == 10000);            // a double that is an integer is fine
  CHECK(u.seed == 9007199254740993);  // 2^53 + 1: exact
  CHECK(!std::signbit(u.ratio));

  scratch_dir dir("options-config");
  const fs::path cfg = dir.file("c.json", R"({"ratio": 0.25, "count": 60, "seed": 9007199254740992,
                                              "out": "from-file", "mode": "b"})");
  table v;
  CHECK(v.parse({"--count", "70", "--config", cfg.string()}));  // the file first, then flags
  CHECK(v.ratio == 0.25);
  CHECK(v.count == 70);
  CHECK(v.seed == 9007199254740992);
  CHECK(v.out == "from-file");
  CHECK(v.mode == "b");

  table w;
  CHECK(!w.parse({"--ratio", "0.1", "--help"}));
  CHECK(contains(w.o.usage(), "--seed"));
  CHECK(contains(w.o.usage(), "([0, 9223372036854775807])"));
  CHECK(contains(w.o.usage(), "((0, 10])"));
  CHECK(contains(w.o.usage(), "(a|b)"));
}

TEST_CASE("options: to_json gives numbers as numbers and reads back as a config file") {
  table t;
  CHECK(t.parse({"--ratio", "-0.1", "--speed", "1e-300", "--count", "777", "--seed",
                 "9007199254740993", "--out", "x y", "--mode", "b"}));
  const io::json j = t.o.to_json();
  CHECK(j["ratio"].is_number_float());
  CHECK(j["count"].is_number_integer());
  CHECK(j["seed"].get<std::int64_t>() == 9007199254740993);  // exact, not through a double
  CHECK(j["mode"] == "b");
  std::vector<std::string> keys;
  for (const auto& [k, v] : j.items()) keys.push_back(k);
  CHECK(keys == std::vector<std::string>{"ratio", "speed", "count", "seed", "out", "mode"});

  // A config file's numbers are doubles: 2^53 is exact there (2^53 + 1 would be refused).
  table u;
  u.seed = 9007199254740992;
  scratch_dir dir("options-to-json");
  const fs::path cfg = dir.file("c.json", io::json_text(u.o.to_json()));
  table v;
  CHECK(v.parse({"--config", cfg.string()}));
  CHECK(v.ratio == u.ratio);
  CHECK(v.speed == u.speed);
  CHECK(v.count == u.count);
  CHECK(v.seed == u.seed);
  CHECK(v.out == u.out);
  CHECK(v.mode == u.mode);

  // An empty text option (not given) is left out, since a config may not hold an empty text.
  table w;
  w.out.clear();
  CHECK(!w.o.to_json().contains("out"));
}

TEST_CASE("options: bad flags are refused with one line naming the flag and the allowed range") {
  struct bad {
    std::vector<std::string> args;
    std::vector<std::string_view> words;
  };
  const std::vector<bad> cases = {
      {{"--bogus", "1"}, {"unknown option --bogus"}},
      {{"--bogus=1"}, {"unknown option --bogus"}},
      {{"--"}, {"unexpected argument '--'"}},
      {{"-x"}, {"unexpected argument '-x'"}},
      {{"positional"}, {"unexpected argument 'positional'"}},
      {{"--ratio"}, {"--ratio: missing value (expected a number in [-0.5, 0.5])"}},
      {{"--count", "--ratio", "0"},
       {"--count: missing value (expected an integer in [50, 5000000])"}},
      {{"--mode"}, {"--mode: missing value (expected one of a|b)"}},
      {{"--out"}, {"--out: missing value (expected a text)"}},
      {{"--config"}, {"--config: missing value (expected a file)"}},
      {{"--config="}, {"--config: empty value"}},
      {{"--config", "a", "--config", "b"}, {"--config: given twice"}},
      {{"--out="}, {"--out: empty value"}},
      {{"--ratio", "abc"}, {"--ratio = 'abc' is not a number", "[-0.5, 0.5]"}},
      {{"--ratio="}, {"--ratio = '' is not a number"}},
      {{"--ratio", " 0.1"}, {"is not a number"}},
      {{"--ratio", "0.1 "}, {"is not a number"}},
      {{"--ratio", "0x10"}, {"is not a number"}},
      {{"--ratio", "+-0.1"}, {"--ratio = '+-0.1' is not a number"}},
      {{"--ratio", "++0.1"}, {"is not a number"}},
      {{"--ratio", "+"}, {"is not a number"}},
      {{"--ratio", "1,5"}, {"is not a number"}},
      {{"--ratio", "nan"}, {"--ratio = nan is not finite", "[-0.5, 0.5]"}},
      {{"--ratio", "-nan"}, {"is not finite"}},
      {{"--ratio", "inf"}, {"--ratio = inf is not finite"}},
      {{"--ratio", "-inf"}, {"--ratio = -inf is not finite"}},
      {{"--ratio", "infinity"}, {"is not finite"}},
      {{"--ratio", "1e999"}, {"--ratio = '1e999' is not representable as a double"}},
      {{"--ratio", "-1e999"}, {"is not representable as a double"}},
      {{"--ratio", "1e-999"}, {"is not representable as a double"}},
      {{"--ratio", "0.6"}, {"--ratio = 0.6 is outside the allowed range [-0.5, 0.5]"}},
      {{"--ratio", "-0.5000001"}, {"is outside the allowed range [-0.5, 0.5]"}},
      {{"--speed", "0"}, {"--speed = 0 is outside the allowed range (0, 10]"}},
      {{"--speed", "-0"}, {"--speed = -0 is outside the allowed range (0, 10]"}},
      {{"--speed", "1e308"}, {"is outside the allowed range (0, 10]"}},
      {{"--count", "49"}, {"--count = 49 is outside the allowed range of integers [50, 5000000]"}},
      {{"--count", "2.5"}, {"--count = 2.5 is not an integer"}},
      {{"--count", "1e-1"}, {"is not an integer"}},
      {{"--count", "abc"}, {"--count = 'abc' is not a number", "integers [50, 5000000]"}},
      {{"--count", "nan"}, {"--count = nan is not finite"}},
      {{"--count", "1e999"}, {"is not representable as a double"}},
      {{"--count", "1e18"}, {"--count = 1000000000000000000 is outside the allowed range"}},
      {{"--seed", "-1"}, {"--seed = -1 is outside the allowed range"}},
      {{"--seed", "9223372036854775808"},
       {"--seed = '9223372036854775808' is outside the allowed range", "9223372036854775807"}},
      {{"--seed", "99999999999999999999999"}, {"is outside the allowed range"}},
      {{"--seed", "9.3e18"}, {"--seed = 9.3e+18 is outside the allowed range"}},
      {{"--seed", "9223372036854775807.0"}, {"is outside the allowed range"}},  // 2^63 as a double
      {{"--mode", "c"}, {"--mode = 'c' is not one of a|b"}},
      {{"--mode", "A"}, {"is not one of a|b"}},
      {{"--mode", "a\nb"}, {"--mode = 'a\\nb' is not one of a|b"}},
      {{"--bogus\n", "1"}, {"unknown option --bogus\\n"}},
  };
  for (const bad& b : cases) {
    std::string all;
    for (const auto& a : b.args) all += a + " ";
    CAPTURE(all);
    table t;
    const std::string msg = t.refused(b.args);
    INFO(msg);
    CHECK(one_line(msg));
    for (const auto w : b.words) CHECK(contains(msg, w));
  }
}

TEST_CASE("options: a refused value leaves its parameter as it was") {
  table t;
  CHECK(contains(t.refused({"--ratio", "0.9"}), "--ratio"));
  CHECK(t.ratio == 0.2);
  CHECK(contains(t.refused({"--seed", "9223372036854775808"}), "--seed"));
  CHECK(t.seed == 1);
  CHECK(contains(t.refused({"--mode", "z"}), "--mode"));
  CHECK(t.mode == "a");
}

TEST_CASE("options: bad config files are refused with one line naming the file and the key") {
  scratch_dir dir("options-bad-config");
  struct bad {
    std::string name, text;
    std::vector<std::string_view> words;
  };
  const std::vector<bad> cases = {
      {"empty.json", "", {"empty.json:1:1: empty config"}},
      {"blank.json", "\n\n", {"blank.json:3:1: empty config"}},
      {"truncated.json",
       R"({"ratio": 0.1, "count": 6)",
       {"truncated.json:1:26: syntax error", "unexpected end of input"}},
      {"half-key.json",
       R"({"ratio": 0.1, "cou)",
       {"half-key.json:1:20: syntax error", "missing closing quote"}},
      {"garbage.bin",
       std::string("\x7f"
                   "ELF\x02\x01\x01\0\0",
                   9),
       {"garbage.bin:1:1: expected '{'"}},
      {"unknown.json", R"({"ratio": 0.1, "bogus": 1})", {"unknown.json: unknown key \"bogus\""}},
      {"string-for-number.json",
       R"({"ratio": "0.1"})",
       {"key \"ratio\" must be a number, not a string", "[-0.5, 0.5]"}},
      {"number-for-string.json", R"({"out": 3})", {"key \"out\" must be a string"}},
      {"number-for-choice.json", R"({"mode": 1})", {"key \"mode\" must be a string"}},
      {"bool.json", R"({"ratio": true})", {"key \"ratio\": booleans are not used"}},
      {"range.json",
       R"({"ratio": 0.7})",
       {"range.json: key \"ratio\" = 0.7 is outside the allowed range [-0.5, 0.5]"}},
      {"open.json", R"({"speed": 0})", {"key \"speed\" = 0 is outside the allowed range (0, 10]"}},
      {"integer.json", R"({"count": 60.5})", {"key \"count\" = 60.5 is not an integer"}},
      {"big-integer.json",
       R"({"seed": 9007199254740994})",
       {"key \"seed\"", "integers up to 2^53", "use --seed"}},
      {"huge.json", R"({"ratio": 1e999})", {"huge.json:1:11: the number 1e999 is beyond"}},
      {"choice.json", R"({"mode": "z"})", {"key \"mode\" = 'z' is not one of a|b"}},
      {"empty-text.json", R"({"out": ""})", {"key \"out\": empty value"}},
      {"config-key.json", R"({"config": "other.json"})", {"unknown key \"config\""}},
  };
  for (const bad& b : cases) {
    CAPTURE(b.name);
    const fs::path file = dir.file(b.name, b.text);
    table t;
    const std::string msg = t.refused({"--config", file.string()});
    INFO(msg);
    CHECK(one_line(msg));
    CHECK(contains(msg, file.string()));
    for (const auto w : b.words) CHECK(contains(msg, w));
  }

  SUBCASE("a file that is not there, a directory, a file too large") {
    table t;
    const fs::path missing = dir.path / "missing.json";
    check_message(t.refused({"--config", missing.string()}),
                  {"--config: cannot read ", missing.string(), "No such file or directory"});
    check_message(t.refused({"--config", dir.path.string()}),
                  {"--config: cannot read ", dir.path.string(), "Is a directory"});
    const fs::path big = dir.file("big.json", std::string(io::options::max_config_bytes + 1, ' '));
    check_message(t.refused({"--config", big.string()}),
                  {big.string(), "larger than 1048576 bytes"});
    if (fs::exists("/dev/zero"))  // refused after 1 MiB, not read forever
      check_message(t.refused({"--config", "/dev/zero"}), {"/dev/zero", "larger than"});
  }
}

TEST_CASE("make_output_directory: creates, or refuses with one line and leaves nothing behind") {
  scratch_dir dir("options-out");
  const fs::path plain = dir.file("plain", "x");

  SUBCASE("nested new directories are made, and the write test leaves no file") {
    const fs::path out = dir.path / "a" / "b" / "c";
    CHECK(io::make_output_directory(out.string()) == out);
    CHECK(fs::is_directory(out));
    CHECK(fs::is_empty(out));
    CHECK(io::make_output_directory(out.string()) == out);  // an existing one is fine
  }
  SUBCASE("a path under a regular file") {
    const fs::path out = plain / "x" / "y";
    check_message(refusal([&] { io::make_output_directory(out.string()); }),
                  {"--out " + out.string() + ": cannot create the directory", "Not a directory"});
    CHECK(dir.names() == std::vector<std::string>{"plain"});
  }
  SUBCASE("a regular file") {
    check_message(refusal([&] { io::make_output_directory(plain.string()); }),
                  {"--out " + plain.string() + ": cannot create the directory"});
    CHECK(io::read_file(plain) == "x");
  }
  SUBCASE("an empty path") {
    check_message(refusal([&] { io::make_output_directory(""); }), {"--out : empty path"});
  }
  SUBCASE("a read-only directory: refused, and the levels made for it are removed") {
    const fs::path locked = dir.path / "locked";
    fs::create_directory(locked);
    fs::permissions(locked, fs::perms::owner_read | fs::perms::owner_exec);
    if (::geteuid() == 0) {
      MESSAGE("running as root, which may write anywhere: read-only case not checked");
    } else {
      check_message(refusal([&] { io::make_output_directory(locked.string()); }),
                    {"--out " + locked.string() + ": cannot write into the directory"});
      CHECK(fs::is_empty(locked));
    }
    fs::permissions(locked, fs::perms::owner_all);
    const fs::path sub = dir.path / "writable" / "sub";
    fs::create_directories(sub);
    fs::permissions(sub, fs::perms::owner_read | fs::perms::owner_exec);
    if (::geteuid() != 0) {
      const fs::path deeper = sub / "x" / "y";
      check_message(refusal([&] { io::make_output_directory(deeper.string()); }),
                    {"--out " + deeper.string() + ": cannot create the directory"});
      CHECK(fs::is_empty(sub));
    }
    fs::permissions(sub, fs::perms::owner_all);
  }
}

TEST_CASE("guarded_main: exit 0 on success, 2 for bad input, 1 for other failures") {
  CHECK(io::guarded_main("t", [] { return 0; }) == 0);
  CHECK(io::guarded_main("t", [] { return 3; }) == 3);
  CHECK(io::guarded_main("t", []() -> int { throw parameter_error("bad --x"); }) == 2);
  CHECK(io::guarded_main("t", []() -> int { throw io_error("cannot write f"); }) == 1);
  CHECK(io::guarded_main("t", []() -> int { throw std::runtime_error("unstable"); }) == 1);
}
