#pragma once
/// @file
/// @brief Command-line and config-file parameters of the example programs: one table of named,
/// typed, range-checked parameters that both `--name value` flags and a flat JSON config file
/// (`{"name": value, ...}`) fill. Flags override the file. Every error is one line that names
/// the flag or key.

#include "rockdem/core/error.hpp"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

namespace rockdem::io {

/// @brief A flat JSON object: key -> number, string or bool, in file order.
using json_value = std::variant<double, std::string, bool>;
using json_object = std::vector<std::pair<std::string, json_value>>;

namespace detail {

class json_reader {
public:
  json_reader(std::string_view text, std::string source) : s_(text), src_(std::move(source)) {}

  json_object parse() {
    json_object out;
    ws();
    if (at_end()) fail("empty config (expected a JSON object)");
    expect('{');
    ws();
    if (peek() == '}') {
      ++i_;
    } else {
      for (;;) {
        ws();
        std::string key = string();
        for (const auto& [k, v] : out)
          if (k == key) fail("key \"" + key + "\" appears twice");
        ws();
        expect(':');
        ws();
        out.emplace_back(std::move(key), value());
        ws();
        if (peek() == ',') {
          ++i_;
          continue;
        }
        expect('}');
        break;
      }
    }
    ws();
    if (!at_end()) fail("unexpected text after the closing brace");
    return out;
  }

private:
  std::string_view s_;
  std::string src_;
  std::size_t i_ = 0;

  bool at_end() const { return i_ >= s_.size(); }
  char peek() const { return at_end() ? '\0' : s_[i_]; }
  [[noreturn]] void fail(const std::string& what) const {
    std::size_t line = 1, col = 1;
    for (std::size_t k = 0; k < std::min(i_, s_.size()); ++k) {
      if (s_[k] == '\n') {
        ++line;
        col = 1;
      } else {
        ++col;
      }
    }
    throw parameter_error(src_ + ":" + std::to_string(line) + ":" + std::to_string(col) + ": " +
                          what);
  }
  void ws() {
    while (!at_end() && (s_[i_] == ' ' || s_[i_] == '\t' || s_[i_] == '\n' || s_[i_] == '\r')) ++i_;
  }
  void expect(char c) {
    if (peek() != c) {
      if (at_end()) fail(std::string("truncated: expected '") + c + "'");
      fail(std::string("expected '") + c + "', found '" + peek() + "'");
    }
    ++i_;
  }
  std::string string() {
    expect('"');
    std::string out;
    for (;;) {
      if (at_end()) fail("truncated string");
      const char c = s_[i_++];
      if (c == '"') break;
      if (static_cast<unsigned char>(c) < 0x20) fail("control character in a string");
      if (c == '\\') {
        if (at_end()) fail("truncated escape");
        const char e = s_[i_++];
        switch (e) {
          case '"':
            out += '"';
            break;
          case '\\':
            out += '\\';
            break;
          case '/':
            out += '/';
            break;
          case 'n':
            out += '\n';
            break;
          case 't':
            out += '\t';
            break;
          default:
            fail(std::string("unsupported escape \\") + e);
        }
      } else {
        out += c;
      }
    }
    return out;
  }
  json_value value() {
    const char c = peek();
    if (c == '"') return string();
    if (s_.substr(i_, 4) == "true") {
      i_ += 4;
      return true;
    }
    if (s_.substr(i_, 5) == "false") {
      i_ += 5;
      return false;
    }
    if (c == '{' || c == '[') fail("nested objects and arrays are not supported: use flat keys");
    if (at_end()) fail("truncated: expected a value");
    const std::size_t start = i_;
    while (!at_end() && std::string_view("+-0123456789.eE").find(s_[i_]) != std::string_view::npos)
      ++i_;
    double v = 0;
    const auto [p, ec] = std::from_chars(s_.data() + start, s_.data() + i_, v);
    if (start == i_ || ec != std::errc() || p != s_.data() + i_) {
      i_ = start;
      fail("expected a number, a string, true or false");
    }
    return v;
  }
};

inline bool parse_number(std::string_view text, double& out) {
  if (text.empty()) return false;
  const char* b = text.data();
  if (*b == '+') ++b;
  const auto [p, ec] = std::from_chars(b, text.data() + text.size(), out);
  return ec == std::errc() && p == text.data() + text.size();
}

}  // namespace detail

/// @brief Parse a flat JSON object; `source` names it in error messages.
inline json_object parse_json_object(std::string_view text, const std::string& source = "config") {
  return detail::json_reader(text, source).parse();
}

/// @brief The parameter table of one program.
class options {
public:
  explicit options(std::string program, std::string summary)
      : program_(std::move(program)), summary_(std::move(summary)) {}

  /// @brief A real parameter in [lo, hi] (or (lo, hi] when `open_lo`).
  options& real(std::string name, double& ref, double lo, double hi, std::string help,
                bool open_lo = false) {
    entries_.push_back({std::move(name),
                        std::move(help),
                        kind::real,
                        &ref,
                        nullptr,
                        nullptr,
                        lo,
                        hi,
                        open_lo,
                        {}});
    return *this;
  }
  options& integer(std::string name, std::int64_t& ref, std::int64_t lo, std::int64_t hi,
                   std::string help) {
    entries_.push_back({std::move(name),
                        std::move(help),
                        kind::integer,
                        nullptr,
                        &ref,
                        nullptr,
                        static_cast<double>(lo),
                        static_cast<double>(hi),
                        false,
                        {}});
    return *this;
  }
  options& text(std::string name, std::string& ref, std::string help) {
    entries_.push_back(
        {std::move(name), std::move(help), kind::text, nullptr, nullptr, &ref, 0, 0, false, {}});
    return *this;
  }
  options& choice(std::string name, std::string& ref, std::vector<std::string> choices,
                  std::string help) {
    entries_.push_back({std::move(name), std::move(help), kind::choice, nullptr, nullptr, &ref, 0,
                        0, false, std::move(choices)});
    return *this;
  }

  /// @brief Fill the table from argv. Returns false if --help was given (usage printed to `out`).
  /// `--config FILE` is read first, wherever it appears; the other flags then override it.
  bool parse(int argc, const char* const* argv, std::ostream& out) {
    std::vector<std::pair<std::string, std::string>> flags;
    std::string config;
    for (int k = 1; k < argc; ++k) {
      const std::string_view a = argv[k];
      if (a == "--help" || a == "-h") {
        out << usage();
        return false;
      }
      if (a.substr(0, 2) != "--" || a.size() == 2)
        throw parameter_error("unexpected argument '" + std::string(a) + "' (see --help)");
      std::string name(a.substr(2));
      std::string value;
      const auto eq = name.find('=');
      if (eq != std::string::npos) {
        value = name.substr(eq + 1);
        name = name.substr(0, eq);
      }
      if (name != "config" && !find(name))
        throw parameter_error("unknown option --" + name + " (see --help)");
      if (eq == std::string::npos) {
        if (k + 1 >= argc) throw parameter_error("--" + name + ": missing value");
        value = argv[++k];
      }
      if (name == "config") {
        config = value;
        continue;
      }
      flags.emplace_back(std::move(name), std::move(value));
    }
    if (!config.empty()) load_config(config);
    for (const auto& [name, value] : flags) set_from_text(*find(name), value, "--" + name);
    return true;
  }

  /// @brief Read a flat JSON config file; unknown keys are errors.
  void load_config(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw parameter_error("--config " + path + ": cannot open the file");
    std::stringstream ss;
    ss << in.rdbuf();
    for (const auto& [key, value] : parse_json_object(ss.str(), path)) {
      entry* e = find(key);
      if (!e) throw parameter_error(path + ": unknown key \"" + key + "\"");
      const std::string where = path + ": key \"" + key + "\"";
      if (const double* d = std::get_if<double>(&value)) {
        if (e->k == kind::text || e->k == kind::choice)
          throw parameter_error(where + " must be a string");
        set_number(*e, *d, where);
      } else if (const std::string* s = std::get_if<std::string>(&value)) {
        if (e->k == kind::real || e->k == kind::integer)
          throw parameter_error(where + " must be a number, not a string");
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
        u << " (" << (e.open_lo ? "(" : "[") << rockdem::detail::format_value(e.lo) << ", "
          << rockdem::detail::format_value(e.hi) << "])";
      }
      u << "\n";
    }
    return u.str();
  }

  /// @brief Every parameter and its value, for summaries: (name, value as text).
  std::vector<std::pair<std::string, std::string>> values() const {
    std::vector<std::pair<std::string, std::string>> v;
    for (const auto& e : entries_) v.emplace_back(e.name, current(e));
    return v;
  }

private:
  enum class kind { real, integer, text, choice };
  struct entry {
    std::string name, help;
    kind k;
    double* d;
    std::int64_t* i;
    std::string* s;
    double lo, hi;
    bool open_lo;
    std::vector<std::string> choices;
  };
  std::string program_, summary_;
  std::vector<entry> entries_;

  entry* find(const std::string& name) {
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
  void set_number(entry& e, double v, const std::string& where) {
    if (!std::isfinite(v)) throw parameter_error(where + ": value must be finite");
    const bool below = e.open_lo ? !(v > e.lo) : !(v >= e.lo);
    if (below || !(v <= e.hi))
      throw parameter_error(where + " = " + rockdem::detail::format_value(v) +
                            " is outside the allowed range " + (e.open_lo ? "(" : "[") +
                            rockdem::detail::format_value(e.lo) + ", " +
                            rockdem::detail::format_value(e.hi) + "]");
    if (e.k == kind::integer) {
      if (v != std::floor(v)) throw parameter_error(where + " must be an integer");
      *e.i = static_cast<std::int64_t>(v);
    } else {
      *e.d = v;
    }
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
      std::string all;
      for (std::size_t q = 0; q < e.choices.size(); ++q) all += (q ? "|" : "") + e.choices[q];
      throw parameter_error(where + " = '" + text + "' is not one of " + all);
    }
    double v = 0;
    if (!detail::parse_number(text, v))
      throw parameter_error(where + " = '" + text + "' is not a number");
    set_number(e, v, where);
  }
};

}  // namespace rockdem::io
