#pragma once
/// @file
/// @brief Command-line and config-file parameters of the example programs: one table of named,
/// typed, range-checked parameters that both `--name value` flags and a flat JSON config file
/// (`{"name": value, ...}`) fill. Flags override the file. Every error is one line that names
/// the flag or key (and, for a number, the allowed range); text taken from the input is quoted
/// with its control characters escaped, so that no input can break the message over lines.

#include "rockdem/core/error.hpp"
#include "rockdem/io/atomic_file.hpp"
#include "rockdem/io/json.hpp"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

namespace rockdem::io {

namespace detail {

/// @brief Read all of `text` as a number of type T (a leading '+' allowed, no space):
/// std::errc{} on success, result_out_of_range when it is a number T cannot hold (1e999,
/// 1e-999, an integer beyond 64 bits), invalid_argument otherwise (`out` then unchanged).
template <class T>
std::errc parse_number(std::string_view text, T& out) {
  const bool plus = !text.empty() && text.front() == '+';
  if (plus) text.remove_prefix(1);
  if (text.empty() || (plus && (text.front() == '+' || text.front() == '-')))
    return std::errc::invalid_argument;
  T v{};
  const auto [p, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (p != text.data() + text.size()) return std::errc::invalid_argument;
  if (ec == std::errc()) out = v;
  return ec == std::errc() || ec == std::errc::result_out_of_range ? ec
                                                                   : std::errc::invalid_argument;
}

}  // namespace detail

/// @brief The parameter table of one program.
class options {
public:
  /// @brief Config files larger than this are refused (a typo such as `--config /dev/zero`
  /// would otherwise read forever); a real one is a few hundred bytes.
  static constexpr std::size_t max_config_bytes = std::size_t{1} << 20;

  explicit options(std::string program, std::string summary)
      : program_(std::move(program)), summary_(std::move(summary)) {}

  /// @brief A real parameter in [lo, hi] (or (lo, hi] when `open_lo`).
  options& real(std::string name, double& ref, double lo, double hi, std::string help,
                bool open_lo = false) {
    entry e = make(std::move(name), std::move(help), kind::real);
    e.d = &ref;
    e.lo = lo;
    e.hi = hi;
    e.open_lo = open_lo;
    entries_.push_back(std::move(e));
    return *this;
  }
  /// @brief An integer parameter in [lo, hi], read exactly (not through a double) from a flag;
  /// `--n 1e4` is accepted too, as is 1e4 in a config file, whose numbers are doubles: there an
  /// integer beyond 2^53, which a double cannot hold exactly, is refused.
  options& integer(std::string name, std::int64_t& ref, std::int64_t lo, std::int64_t hi,
                   std::string help) {
    entry e = make(std::move(name), std::move(help), kind::integer);
    e.i = &ref;
    e.ilo = lo;
    e.ihi = hi;
    e.lo = static_cast<double>(lo);
    e.hi = static_cast<double>(hi);
    entries_.push_back(std::move(e));
    return *this;
  }
  options& text(std::string name, std::string& ref, std::string help) {
    entry e = make(std::move(name), std::move(help), kind::text);
    e.s = &ref;
    entries_.push_back(std::move(e));
    return *this;
  }
  options& choice(std::string name, std::string& ref, std::vector<std::string> choices,
                  std::string help) {
    entry e = make(std::move(name), std::move(help), kind::choice);
    e.s = &ref;
    e.choices = std::move(choices);
    entries_.push_back(std::move(e));
    return *this;
  }

  /// @brief Mark the parameter registered last as a run setting: where or how the program runs
  /// (its output directory, its thread count), not what it computes. Run settings stay out of
  /// to_json(), so that a summary is the same for the same computation wherever it ran.
  options& run_setting() {
    if (entries_.empty()) throw std::logic_error("options::run_setting: no parameter yet");
    entries_.back().setting = true;
    return *this;
  }

  /// @brief Fill the table from argv. Returns false if --help was given (usage printed to `out`)
  /// or --check (every flag and the config file read and checked, nothing run: how a sweep
  /// checks its runs before it starts them); check_only() then tells which.
  /// `--config FILE` is read first, wherever it appears; the other flags then override it. A
  /// flag's value is the next argument, or follows `=`; a next argument that starts with `--`
  /// is taken for a forgotten value (negative numbers have one dash).
  bool parse(int argc, const char* const* argv, std::ostream& out) {
    std::vector<std::pair<std::string, std::string>> flags;
    std::string config;
    bool have_config = false;
    for (int k = 1; k < argc; ++k) {
      const std::string_view a = argv[k];
      if (a == "--help" || a == "-h") {
        out << usage();
        return false;
      }
      if (a == "--check") {
        check_ = true;
        continue;
      }
      if (a.substr(0, 2) != "--" || a.size() == 2)
        throw parameter_error("unexpected argument '" + detail::printable(a) + "' (see --help)");
      std::string name(a.substr(2));
      std::string value;
      const auto eq = name.find('=');
      if (eq != std::string::npos) {
        value = name.substr(eq + 1);
        name.resize(eq);
      }
      if (name != "config" && !find(name))
        throw parameter_error("unknown option --" + detail::printable(name) + " (see --help)");
      if (eq == std::string::npos) {
        if (k + 1 >= argc || std::string_view(argv[k + 1]).substr(0, 2) == "--")
          throw parameter_error("--" + name + ": missing value (expected " + expected(name) + ")");
        value = argv[++k];
      }
      if (name == "config") {
        if (have_config) throw parameter_error("--config: given twice (one file a run)");
        if (value.empty()) throw parameter_error("--config: empty value (expected a file)");
        have_config = true;
        config = value;
        continue;
      }
      flags.emplace_back(std::move(name), std::move(value));
    }
    if (have_config) load_config(config);
    for (const auto& [name, value] : flags) set_from_text(*find(name), value, "--" + name);
    return !check_;
  }

  /// @brief Whether the last parse() met --check.
  bool check_only() const { return check_; }

  /// @brief Read a flat JSON config file (apply_config); errors name the file.
  void load_config(const std::string& path) {
    std::string bytes;
    try {
      bytes = read_file(path, max_config_bytes);
    } catch (const io_error& e) {
      throw parameter_error(std::string("--config: ") + e.what());
    }
    apply_config(bytes, path);
  }

  /// @brief Set the parameters from the flat JSON object `text`; unknown keys, a string for a
  /// number, a number for a string and booleans are errors, as are the values flags refuse.
  /// `source` names the text in error messages.
  void apply_config(std::string_view text, const std::string& source) {
    const std::string src = detail::printable(source);
    for (const auto& [key, value] : parse_json_object(text, source)) {
      entry* e = find(key);
      if (!e) throw parameter_error(src + ": unknown key \"" + detail::printable(key) + "\"");
      const std::string where = src + ": key \"" + detail::printable(key) + "\"";
      if (const double* d = std::get_if<double>(&value)) {
        if (e->k == kind::text || e->k == kind::choice)
          throw parameter_error(where + " must be a string");
        // Past 2^53 a double skips integers: 9007199254740993 would be read as ...992. Out
        // of range is said first, by set_number.
        if (e->k == kind::integer && std::abs(*d) > 9007199254740992.0 && *d >= e->lo &&
            *d <= e->hi)
          throw parameter_error(where + " = " + rockdem::detail::format_value(*d) +
                                ": a config file holds integers up to 2^53 exactly (use --" +
                                e->name + " for a larger one)");
        set_number(*e, *d, where);
      } else if (const std::string* s = std::get_if<std::string>(&value)) {
        if (e->k == kind::real || e->k == kind::integer)
          throw parameter_error(where + " must be a number, not a string" + range_text(*e));
        set_from_text(*e, *s, where);
      } else {
        throw parameter_error(where + ": booleans are not used by this program");
      }
    }
  }

  std::string usage() const {
    std::ostringstream u;
    u << "usage: " << program_ << " [--name value ...] [--config FILE]\n" << summary_ << "\n\n";
    u << "  --help                 this text\n";
    u << "  --check                read and check the options, run nothing (exit status 0: "
         "valid)\n";
    u << "  --config FILE          flat JSON object {\"name\": value, ...} with any of the "
         "options below; flags override it\n";
    for (const auto& e : entries_) {
      std::string left = "  --" + e.name;
      left.resize(std::max<std::size_t>(left.size() + 1, 25), ' ');
      u << left << e.help << " [" << current(e) << "]";
      if (e.k == kind::choice) {
        u << " (";
        for (std::size_t q = 0; q < e.choices.size(); ++q) u << (q ? "|" : "") << e.choices[q];
        u << ")";
      } else if (e.k != kind::text) {
        u << " (" << range(e) << ")";
      }
      u << "\n";
    }
    return u.str();
  }

  /// @brief Every parameter and its value as a JSON object in registration order, numbers as
  /// numbers and text as strings: the `parameters` of a summary.json, which reads back as a
  /// --config file of the same program. A text option left empty (not given: a text value
  /// cannot be empty) is left out, and so are the run settings (run_setting()).
  json to_json() const { return values(false); }

  /// @brief The run settings and their values (the complement of to_json()).
  json run_settings_json() const { return values(true); }

private:
  json values(bool settings) const {
    json j = json::object();
    for (const auto& e : entries_) {
      if (e.setting != settings) continue;
      if (e.k == kind::real)
        j[e.name] = *e.d;
      else if (e.k == kind::integer)
        j[e.name] = *e.i;
      else if (!e.s->empty())
        j[e.name] = *e.s;
    }
    return j;
  }

  enum class kind { real, integer, text, choice };
  struct entry {
    std::string name, help;
    kind k = kind::real;
    double* d = nullptr;
    std::int64_t* i = nullptr;
    std::string* s = nullptr;
    double lo = 0, hi = 0;  // real bounds; an integer's, rounded, for the usage text
    bool open_lo = false;
    std::int64_t ilo = 0, ihi = 0;  // integer bounds, exact
    std::vector<std::string> choices;
    bool setting = false;  // run_setting(): left out of to_json()
  };
  std::string program_, summary_;
  bool check_ = false;
  std::vector<entry> entries_;

  static entry make(std::string name, std::string help, kind k) {
    entry e;
    e.name = std::move(name);
    e.help = std::move(help);
    e.k = k;
    return e;
  }

  entry* find(std::string_view name) {
    for (auto& e : entries_)
      if (e.name == name) return &e;
    return nullptr;
  }
  static std::string current(const entry& e) {
    switch (e.k) {
      case kind::real:
        return rockdem::detail::format_value(*e.d);
      case kind::integer:
        return std::to_string(*e.i);
      default:
        return *e.s;
    }
  }
  static std::string range(const entry& e) {
    if (e.k == kind::integer)
      return "[" + std::to_string(e.ilo) + ", " + std::to_string(e.ihi) + "]";
    return (e.open_lo ? "(" : "[") + rockdem::detail::format_value(e.lo) + ", " +
           rockdem::detail::format_value(e.hi) + "]";
  }
  static std::string range_text(const entry& e) {
    if (e.k == kind::text) return "";
    if (e.k == kind::choice) {
      std::string all;
      for (std::size_t q = 0; q < e.choices.size(); ++q) all += (q ? "|" : "") + e.choices[q];
      return " one of " + all;  // after "is not"
    }
    return std::string(" (allowed range ") + (e.k == kind::integer ? "integers " : "") + range(e) +
           ")";
  }
  /// @brief What a flag's value must be, for "missing value" messages.
  std::string expected(std::string_view name) {
    const entry* e = find(name);
    if (!e) return "a file";  // --config
    if (e->k == kind::text) return "a text";
    if (e->k == kind::choice) return range_text(*e).substr(1);
    return (e->k == kind::integer ? "an integer in " : "a number in ") + range(*e);
  }
  [[noreturn]] static void out_of_range(const entry& e, const std::string& where,
                                        const std::string& value) {
    throw parameter_error(where + " = " + value + " is outside the allowed range " +
                          (e.k == kind::integer ? "of integers " : "") + range(e));
  }
  void set_integer(entry& e, std::int64_t v, const std::string& where) {
    if (v < e.ilo || v > e.ihi) out_of_range(e, where, std::to_string(v));
    *e.i = v;
  }
  void set_number(entry& e, double v, const std::string& where) {
    if (!std::isfinite(v))
      throw parameter_error(where + " = " + rockdem::detail::format_value(v) + " is not finite" +
                            range_text(e));
    if (e.k == kind::integer) {
      if (v != std::floor(v))
        throw parameter_error(where + " = " + rockdem::detail::format_value(v) +
                              " is not an integer" + range_text(e));
      // [-2^63, 2^63): the doubles that convert to int64 without undefined behaviour.
      if (!(v >= -9223372036854775808.0 && v < 9223372036854775808.0))
        out_of_range(e, where, rockdem::detail::format_value(v));
      set_integer(e, static_cast<std::int64_t>(v), where);
      return;
    }
    const bool below = e.open_lo ? !(v > e.lo) : !(v >= e.lo);
    if (below || !(v <= e.hi)) out_of_range(e, where, rockdem::detail::format_value(v));
    *e.d = v;
  }
  void set_from_text(entry& e, const std::string& text, const std::string& where) {
    if (e.k == kind::text) {
      if (text.empty()) throw parameter_error(where + ": empty value");
      *e.s = text;
      return;
    }
    if (e.k == kind::choice) {
      for (const auto& c : e.choices)
        if (c == text) {
          *e.s = text;
          return;
        }
      throw parameter_error(where + " = '" + detail::printable(text) + "' is not" + range_text(e));
    }
    const std::string quoted = "'" + detail::printable(text) + "'";
    if (e.k == kind::integer) {
      std::int64_t n = 0;
      const std::errc ec = detail::parse_number(text, n);
      if (ec == std::errc()) return set_integer(e, n, where);
      if (ec == std::errc::result_out_of_range) out_of_range(e, where, quoted);
      // else: maybe written as a double (1e4, 2000.0); set_number checks it is an integer
    }
    double v = 0;
    const std::errc ec = detail::parse_number(text, v);
    if (ec == std::errc::result_out_of_range)
      throw parameter_error(where + " = " + quoted +
                            " is not representable as a double (too large or too small)" +
                            range_text(e));
    if (ec != std::errc())
      throw parameter_error(where + " = " + quoted + " is not a number" + range_text(e));
    set_number(e, v, where);
  }
};

}  // namespace rockdem::io
