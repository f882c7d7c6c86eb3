#pragma once
/// @file
/// @brief Numbers as text that read back exactly, and json_writer, a small streaming JSON
/// builder for the summary.json files. The other text writers (csv.hpp, vtk.hpp) share the
/// number format defined here. Nothing here touches a file: the caller writes the string, e.g.
/// with write_file_atomically (atomic_file.hpp).
///
/// @code
///   rockdem::io::json_writer j;
///   j.begin_object()
///       .member("ucs_MPa", 195.47)
///       .member("behaviour", "class_II")
///       .key("local_strain").array(std::vector<double>{1e-3, 2e-3})
///    .end_object();
///   write_file_atomically("summary.json", j.str());
/// @endcode

#include <charconv>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace rockdem::io {

/// @brief Append the shortest decimal that reads back (strtod, std::from_chars, Python's float)
/// as the very same double: std::to_chars without a precision, which guarantees the round trip.
/// Non-finite values come out as `inf`, `-inf` and `nan`, which strtod reads back.
inline void append_number(std::string& out, double v) {
  char buf[32];  // the longest shortest form, "-2.2250738585072014e-308", is 24 characters
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  out += std::string_view(buf, static_cast<std::size_t>(res.ptr - buf));
}

/// @brief Append an integer in decimal (not bool: write bools as words where they occur).
template <std::integral T>
  requires(!std::same_as<T, bool>)
inline void append_number(std::string& out, T v) {
  char buf[24];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  // Through a string_view: GCC 12 warns (-Wrestrict, a known false positive in its
  // std::string, GCC bug 105329) on append(first, last) here.
  out += std::string_view(buf, static_cast<std::size_t>(res.ptr - buf));
}

/// @brief The number as append_number writes it.
template <class T>
  requires std::floating_point<T> ||(std::integral<T> && !std::same_as<T, bool>)inline std::string
      format_number(T v) {
    std::string s;
    append_number(s, v);
    return s;
  }

  /// @brief Append `s` as a JSON string literal, quotes included (RFC 8259 section 7): `"` and
  /// `\` escaped, control characters as `\n`, `\t`, ... or `\u00XX`. Bytes >= 0x80 pass through
  /// unchanged, so UTF-8 input stays UTF-8 (it is not validated).
  inline void append_json_string(std::string& out, std::string_view s) {
    static constexpr char hex[] = "0123456789abcdef";
    out += '"';
    for (const char ch : s) {
      const auto c = static_cast<unsigned char>(ch);
      switch (c) {
        case '"':
          out += "\\\"";
          break;
        case '\\':
          out += "\\\\";
          break;
        case '\b':
          out += "\\b";
          break;
        case '\f':
          out += "\\f";
          break;
        case '\n':
          out += "\\n";
          break;
        case '\r':
          out += "\\r";
          break;
        case '\t':
          out += "\\t";
          break;
        default:
          if (c < 0x20) {
            out += "\\u00";
            out += hex[c >> 4];
            out += hex[c & 0xF];
          } else {
            out += ch;
          }
      }
    }
    out += '"';
  }

  /// @brief A streaming JSON builder: begin/end objects and arrays, keys and values, in document
  /// order. Misuse (a key outside an object, a value where a key is due, closing the wrong
  /// container, a second top-level value) throws std::logic_error at once, so a malformed
  /// document is never produced silently.
  ///
  /// Doubles use append_number's round-trip form; a non-finite double, which JSON cannot spell,
  /// is written as `null`. With `indent > 0` objects put one member per line; arrays keep their
  /// scalars on one line (`[1, 2, 3]`) and put nested containers on their own lines. With
  /// `indent == 0` the output is compact, without any whitespace.
  class json_writer {
  public:
    /// @brief `indent`: spaces per nesting level, 0 for compact output.
    explicit json_writer(int indent = 2) : indent_(indent < 0 ? 0 : indent) {}

    json_writer& begin_object() { return open('{', kind::object); }
    json_writer& end_object() { return close('}', kind::object); }
    json_writer& begin_array() { return open('[', kind::array); }
    json_writer& end_array() { return close(']', kind::array); }

    /// @brief The key of the next member of the current object.
    json_writer& key(std::string_view k) {
      if (stack_.empty() || stack_.back().k != kind::object)
        throw std::logic_error("json_writer: a key outside an object");
      frame& f = stack_.back();
      if (f.key_pending) throw std::logic_error("json_writer: two keys in a row");
      if (f.count > 0) out_ += ',';
      newline(stack_.size());
      append_json_string(out_, k);
      out_ += indent_ > 0 ? ": " : ":";
      f.key_pending = true;
      return *this;
    }

    json_writer& value(double v) {
      before_value(false);
      if (std::isfinite(v))
        append_number(out_, v);
      else
        out_ += "null";
      return *this;
    }
    template <std::integral T>
      requires(!std::same_as<T, bool>)
    json_writer& value(T v) {
      before_value(false);
      append_number(out_, v);
      return *this;
    }
    json_writer& value(bool v) {
      before_value(false);
      out_ += v ? "true" : "false";
      return *this;
    }
    json_writer& value(std::string_view s) {
      before_value(false);
      append_json_string(out_, s);
      return *this;
    }
    json_writer& value(const char* s) { return value(std::string_view(s)); }
    json_writer& value(const std::string& s) { return value(std::string_view(s)); }
    json_writer& value(std::nullptr_t) {
      before_value(false);
      out_ += "null";
      return *this;
    }

    /// @brief `key(k).value(v)`.
    template <class T>
    json_writer& member(std::string_view k, const T& v) {
      key(k);
      return value(v);
    }

    /// @brief A whole array of values, e.g. a std::vector<double> or std::array<double, 9>.
    template <class Range>
    json_writer& array(const Range& r) {
      begin_array();
      for (const auto& v : r) value(v);
      return end_array();
    }

    /// @brief True once one top-level value is written and every container is closed.
    bool complete() const { return done_ && stack_.empty(); }

    /// @brief The document. Throws std::logic_error while it is incomplete.
    const std::string& str() const {
      if (!complete()) throw std::logic_error("json_writer: the document is incomplete");
      return out_;
    }

  private:
    enum class kind { object, array };
    struct frame {
      kind k;
      std::size_t count = 0;     // values (object: members) written so far
      bool key_pending = false;  // object: a key is written and its value is due
      bool multiline = false;    // array: a nested container put the array on several lines
    };

    // Commas, newlines and the bookkeeping before any value, scalar or container.
    void before_value(bool container) {
      if (stack_.empty()) {
        if (done_) throw std::logic_error("json_writer: a second top-level value");
        done_ = true;
        return;
      }
      frame& f = stack_.back();
      if (f.k == kind::object) {
        if (!f.key_pending)
          throw std::logic_error("json_writer: a value without a key in an object");
        f.key_pending = false;
      } else {
        if (f.count > 0) out_ += ',';
        if (container) f.multiline = true;
        if (f.multiline)
          newline(stack_.size());
        else if (f.count > 0 && indent_ > 0)
          out_ += ' ';
      }
      ++f.count;
    }

    json_writer& open(char c, kind k) {
      before_value(true);
      out_ += c;
      stack_.push_back(frame{k});
      return *this;
    }

    json_writer& close(char c, kind k) {
      if (stack_.empty() || stack_.back().k != k)
        throw std::logic_error(std::string("json_writer: '") + c +
                               "' does not close the open container");
      const frame f = stack_.back();
      if (f.key_pending) throw std::logic_error("json_writer: a key without a value");
      stack_.pop_back();
      const bool lines = f.k == kind::object ? f.count > 0 : f.multiline;
      if (lines) newline(stack_.size());
      out_ += c;
      return *this;
    }

    void newline(std::size_t depth) {
      if (indent_ == 0) return;
      out_ += '\n';
      out_.append(depth * static_cast<std::size_t>(indent_), ' ');
    }

    std::string out_;
    std::vector<frame> stack_;
    int indent_;
    bool done_ = false;
  };

}  // namespace rockdem::io
