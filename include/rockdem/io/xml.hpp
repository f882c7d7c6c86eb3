#pragma once
/// @file
/// @brief XML text escaping, shared by the SVG pictures (svg.hpp) and the ParaView collection
/// files (pvd.hpp).

#include <string>
#include <string_view>

namespace rockdem::io::detail {

/// @brief `s` as XML character data or an attribute value: & < > " ' as entities; control
/// characters other than tab and newline, which XML 1.0 does not allow, left out.
inline std::string xml_escaped(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (const char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        if (static_cast<unsigned char>(c) >= 0x20 || c == '\t' || c == '\n') out += c;
    }
  }
  return out;
}

}  // namespace rockdem::io::detail
