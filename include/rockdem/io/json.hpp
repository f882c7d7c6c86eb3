#pragma once
/// @file
/// @brief JSON through nlohmann::json (https://github.com/nlohmann/json; CMake target
/// rockdem::io): `io::json`, whose objects keep their members in insertion order, for the
/// summary.json files; json_text and write_json_file, its text; and parse_json_object, the
/// strict reader of the flat config objects (`{"name": value, ...}`) that options.hpp reads.
///
/// @code
///   rockdem::io::json j;
///   j["ucs_MPa"] = 195.47;
///   j["behaviour"] = "class_II";
///   j["local_strain"] = std::vector<double>{1e-3, 2e-3};
///   rockdem::io::write_json_file("summary.json", j);
/// @endcode
///
/// What the text holds:
///  - a double is written in a form that reads back (strtod, std::from_chars, Python's float,
///    parse_json_object) as the very same double, -0.0 included: nlohmann's round-trip digits
///    (Grisu2, the shortest in nearly every case, 17 significant digits at most), with a `.0`
///    on integral values;
///  - NaN and the infinities, which JSON cannot spell (RFC 8259 section 6), are written as
///    `null`, the summaries' "not measured" (e.g. a Young's modulus that a failed run has no
///    secant for); parse_json_object refuses null, so a config file never holds one;
///  - integers (std::int64_t, std::uint64_t, std::size_t, ...) are written exactly, in decimal;
///  - strings are UTF-8: a byte sequence that is not valid UTF-8 (a path from the command line
///    in another encoding) is written with U+FFFD in its place instead of making the file fail.

#include "rockdem/core/error.hpp"
#include "rockdem/io/atomic_file.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <charconv>
#include <cstddef>
#include <filesystem>
#include <iterator>
#include <set>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <variant>
#include <vector>

namespace rockdem::io {

/// @brief A JSON value whose objects keep their members in insertion order, so that a summary
/// lists its results in the order the program writes them.
using json = nlohmann::ordered_json;

/// @brief The text of `j`: `indent` spaces per level, one member or element a line (0: compact,
/// no whitespace). Non-finite numbers become `null`, invalid UTF-8 becomes U+FFFD (file comment).
inline std::string json_text(const json& j, int indent = 2) {
  return j.dump(indent > 0 ? indent : -1, ' ', false, json::error_handler_t::replace);
}

/// @brief Write json_text(j, indent) and a newline to `path` atomically (write_file_atomically).
inline void write_json_file(const std::filesystem::path& path, const json& j, int indent = 2) {
  write_file_atomically(path, json_text(j, indent) + "\n");
}

/// @brief A flat JSON object: key -> number, string or bool, in file order.
using json_value = std::variant<double, std::string, bool>;
using json_object = std::vector<std::pair<std::string, json_value>>;

namespace detail {

/// @brief The config text as nlohmann's lexer reads it, one character at a time, recording how
/// far it has read: its SAX events carry no position. At each event the lexer has read to the
/// end of the token (a number: one character beyond, which it holds back).
class counted_input {
public:
  using iterator_category = std::input_iterator_tag;
  using value_type = char;
  using difference_type = std::ptrdiff_t;
  using pointer = const char*;
  using reference = const char&;

  counted_input(const char* p, std::size_t* read) : p_(p), read_(read) {}
  reference operator*() const { return *p_; }
  counted_input& operator++() {
    ++p_;
    ++*read_;
    return *this;
  }
  counted_input operator++(int) {
    counted_input old = *this;
    ++*this;
    return old;
  }
  bool operator==(const counted_input& o) const { return p_ == o.p_; }

private:
  const char* p_;
  std::size_t* read_;
};

/// @brief nlohmann's SAX interface for parse_json_object: collects the members of the one flat
/// object, refusing what a config cannot hold (nested containers, null, a repeated key, a number
/// beyond a double) and turning nlohmann's parse errors into `source:line:column: what`.
class flat_object_reader {
public:
  flat_object_reader(std::string_view text, std::string source)
      : s_(text), src_(std::move(source)) {}

  json_object parse() {
    std::size_t i = 0;
    while (i < s_.size() && (s_[i] == ' ' || s_[i] == '\t' || s_[i] == '\n' || s_[i] == '\r')) ++i;
    if (i == s_.size()) fail_at(i, "empty config (expected a JSON object)");
    // Checked here, not by nlohmann, which would also take a byte-order mark and any value.
    if (s_[i] != '{') fail_at(i, "expected '{', found '" + printable(s_.substr(i, 1)) + "'");
    // Every refusal throws from a callback below; a parse that stops without one is a defect.
    if (!json::sax_parse(counted_input(s_.data(), &read_),
                         counted_input(s_.data() + s_.size(), &read_), this))
      fail_at(read_, "not a flat JSON object");
    return std::move(out_);
  }

  // --- nlohmann's SAX interface (a callback returning false stops the parse) ---
  bool null() { return not_a_value(4); }
  bool boolean(bool v) { return add(v); }
  bool number_integer(json::number_integer_t v) { return number(static_cast<double>(v)); }
  bool number_unsigned(json::number_unsigned_t v) { return number(static_cast<double>(v)); }
  bool number_float(json::number_float_t v, const std::string& /*text*/) { return number(v); }
  bool string(std::string& v) { return add(std::move(v)); }
  bool binary(json::binary_t& /*unused*/) { return false; }  // not in JSON text
  bool start_object(std::size_t /*unknown*/) {
    if (depth_++ > 0) nested();
    return true;
  }
  bool end_object() {
    closed_ = --depth_ == 0;
    return true;
  }
  bool start_array(std::size_t /*unknown*/) {
    nested();
    return false;
  }
  bool end_array() { return false; }
  bool key(std::string& k) {
    if (!seen_.insert(k).second) fail_at(read_, "key \"" + printable(k) + "\" appears twice");
    key_ = std::move(k);
    return true;
  }
  bool parse_error(std::size_t position, const std::string& token, const json::exception& e) {
    // `position` counts the characters read, the offending one included.
    const std::size_t at = position > 0 ? position - 1 : 0;
    if (closed_) fail_at(at, "unexpected text after the closing brace");
    if (e.id == 406)  // out_of_range.406: a number beyond a double, `position` its end
      fail_at(position >= token.size() ? position - token.size() : at,
              "the number " + printable(token) + " is beyond the range of a double");
    // nlohmann's "[json.exception.parse_error.101] parse error at line 1, column 5: what":
    // the position is ours, the what is kept (its input bytes with control characters escaped).
    std::string_view what = e.what();
    if (const auto c = what.find(", column "); c != std::string_view::npos) {
      if (const auto colon = what.find(": ", c); colon != std::string_view::npos)
        what.remove_prefix(colon + 2);
    }
    std::string line;
    for (const char c : what)  // nlohmann writes control characters of the input as <U+XXXX>
      line += static_cast<unsigned char>(c) < 0x20 || c == 0x7f ? printable({&c, 1})
                                                                : std::string(1, c);
    fail_at(at, line);
  }

private:
  std::string_view s_;
  std::string src_;
  std::size_t read_ = 0;  // characters the lexer has read (counted_input)
  int depth_ = 0;
  bool closed_ = false;  // the top-level object is complete
  std::string key_;
  std::set<std::string, std::less<>> seen_;  // a std::set: a long file stays O(n log n)
  json_object out_;

  [[noreturn]] void fail_at(std::size_t i, const std::string& what) const {
    std::size_t line = 1, col = 1;
    for (std::size_t k = 0; k < std::min(i, s_.size()); ++k) {
      if (s_[k] == '\n') {
        ++line;
        col = 1;
      } else {
        ++col;
      }
    }
    throw parameter_error(printable(src_) + ":" + std::to_string(line) + ":" + std::to_string(col) +
                          ": " + what);
  }
  [[noreturn]] void nested() const {
    fail_at(read_ - 1, "nested objects and arrays are not supported: use flat keys");
  }
  bool not_a_value(std::size_t length) const {
    fail_at(read_ - length, "expected a number, a string, true or false");
  }
  bool add(json_value v) {
    out_.emplace_back(std::move(key_), std::move(v));
    return true;
  }
  // A number is read again from its text, as std::from_chars reads a flag's: "-0" stays
  // negative (nlohmann makes it the integer 0), and 1e-999 is refused like 1e999 (strtod makes
  // it 0). The lexer has read one character beyond the number unless the text ends there.
  bool number(double parsed) {
    std::size_t end = read_;
    if (end > 0 && end <= s_.size() && (s_[end - 1] < '0' || s_[end - 1] > '9')) --end;
    std::size_t start = end;
    while (start > 0 &&
           std::string_view("+-0123456789.eE").find(s_[start - 1]) != std::string_view::npos)
      --start;
    const std::string_view text = s_.substr(start, end - start);
    double v = 0;
    const auto [p, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    if (ec == std::errc::result_out_of_range)
      fail_at(start, "the number " + printable(text) + " is beyond the range of a double");
    return add(ec == std::errc() && p == text.data() + text.size() ? v : parsed);
  }
};

}  // namespace detail

/// @brief Parse a flat JSON object (RFC 8259, top level an object, every value a number, a
/// string, true or false): its members in file order, every number a double (from_chars of its
/// text). Refused, with a parameter_error `source:line:column: what` on one line: empty text,
/// another top-level value, nested objects and arrays, null, a repeated key, a number beyond
/// the range of a double (1e999, 1e-999), text after the closing brace, and everything that is
/// not JSON, invalid UTF-8 included. `source` names the text in the messages.
inline json_object parse_json_object(std::string_view text, const std::string& source = "config") {
  return detail::flat_object_reader(text, source).parse();
}

}  // namespace rockdem::io
