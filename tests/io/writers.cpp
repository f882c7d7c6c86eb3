// Tests of the text writers (io/number.hpp, io/json.hpp, io/csv.hpp, io/svg.hpp, io/vtk.hpp):
// every double read back from CSV, JSON and VTK is the double written (bit for bit, over random
// bit patterns too); JSON escaping, key order, nesting, non-finite numbers as null, and misuse;
// every SVG figure is well-formed XML (a small tag-stack parser below), draws one circle per
// crack in the right panel and group, and survives empty inputs; VTK counts agree with the data.
#include "rockdem/io/csv.hpp"
#include "rockdem/io/json.hpp"
#include "rockdem/io/number.hpp"
#include "rockdem/io/svg.hpp"
#include "rockdem/io/vtk.hpp"

#include <doctest/doctest.h>

#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <map>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace {

using rockdem::vec2;
using rockdem::bond::crack;
using rockdem::bond::crack_mode;
using rockdem::measure::curve_point;

std::vector<std::string> split(std::string_view s, char sep) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t end = s.find(sep, start);
    out.emplace_back(s.substr(start, end - start));
    if (end == std::string_view::npos) return out;
    start = end + 1;
  }
}

std::vector<std::string> lines(std::string_view s) {
  auto l = split(s, '\n');
  if (!l.empty() && l.back().empty()) l.pop_back();  // the final newline
  return l;
}

double parse_double(const std::string& s) {
  double v = 0;
  const auto res = std::from_chars(s.data(), s.data() + s.size(), v);
  REQUIRE(res.ec == std::errc());
  REQUIRE(res.ptr == s.data() + s.size());
  return v;
}

std::uint64_t parse_u64(const std::string& s) {
  std::uint64_t v = 0;
  const auto res = std::from_chars(s.data(), s.data() + s.size(), v);
  REQUIRE(res.ec == std::errc());
  REQUIRE(res.ptr == s.data() + s.size());
  return v;
}

bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

// Doubles that are hard to round-trip: shortest forms with 17 digits, extremes, subnormals.
const std::vector<double> awkward = {0.1,
                                     1.0 / 3.0,
                                     2.0 / 3.0 * 1e-7,
                                     -1.2345678901234567e-5,
                                     5e-324,
                                     2.2250738585072014e-308,
                                     1.7976931348623157e308,
                                     123456789012345680.0,
                                     0.30000000000000004,
                                     -0.0,
                                     0.0};

std::vector<curve_point> sample_curve() {
  std::vector<curve_point> c;
  for (std::size_t i = 0; i < awkward.size(); ++i) {
    curve_point p;
    p.step = 1000 * i + 7;
    p.time = awkward[i] * 1e-3 + 1e-9;
    p.axial_strain = awkward[i];
    p.radial_strain = -awkward[(i + 3) % awkward.size()];
    p.axial_stress = 195.47e6 * awkward[(i + 5) % awkward.size()];
    p.platen_velocity = awkward[(i + 1) % awkward.size()];
    p.platen_displacement = awkward[(i + 2) % awkward.size()];
    p.tensile_cracks = 3 * i;
    p.shear_cracks = std::numeric_limits<std::uint64_t>::max() - i;
    p.ae_energy = awkward[(i + 4) % awkward.size()];
    c.push_back(p);
  }
  return c;
}

std::vector<crack> sample_cracks(std::size_t n, std::uint64_t steps, std::uint64_t seed = 5) {
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<crack> cracks;
  for (std::size_t i = 0; i < n; ++i) {
    crack c;
    c.step = static_cast<std::uint64_t>(u(g) * static_cast<double>(steps));
    c.time = 1e-8 * static_cast<double>(c.step);
    c.position = vec2(0.051 * u(g), 0.143 * u(g));
    c.a = static_cast<rockdem::index_t>(i);
    c.b = static_cast<rockdem::index_t>(i + 1);
    c.mode = u(g) < 0.6 ? crack_mode::tensile : crack_mode::shear;
    c.criterion = u(g) < 0.5 ? rockdem::bond::break_criterion::tension
                             : rockdem::bond::break_criterion::shear;
    c.sigma = (u(g) - 0.7) * 1e8;
    c.tau = (u(g) - 0.5) * 3e8;
    c.energy = 1e-3 * u(g) * u(g);
    cracks.push_back(c);
  }
  return cracks;
}

// ---- a small XML checker: well-formedness and the element tree --------------------------------

struct element {
  std::string name;
  std::map<std::string, std::string> attrs;
  int parent = -1;  // index into the element list, -1 for the root
};

struct xml_result {
  std::string error;  // empty when well-formed
  std::vector<element> elements;
};

bool valid_references(std::string_view text) {
  for (std::size_t i = text.find('&'); i != std::string_view::npos; i = text.find('&', i + 1)) {
    const std::size_t end = text.find(';', i);
    if (end == std::string_view::npos) return false;
    const std::string_view ref = text.substr(i + 1, end - i - 1);
    if (ref != "amp" && ref != "lt" && ref != "gt" && ref != "quot" && ref != "apos" &&
        !(ref.size() > 1 && ref[0] == '#'))
      return false;
  }
  return true;
}

bool name_char(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == ':' ||
         c == '.';
}

// Checks: tags balanced and properly nested, one root element, attributes quoted and unique,
// no '<' in attribute values, only known entity references, nothing but whitespace outside
// the root.
xml_result parse_xml(std::string_view s) {
  xml_result r;
  std::vector<int> stack;
  bool root_seen = false;
  std::size_t i = 0;
  const auto fail = [&](const std::string& why) {
    r.error = why + " at offset " + std::to_string(i);
    return r;
  };
  while (i < s.size()) {
    const std::size_t lt = s.find('<', i);
    const std::string_view chars = s.substr(i, lt == std::string_view::npos ? s.npos : lt - i);
    if (!valid_references(chars)) return fail("bad entity reference in text");
    if (stack.empty() && chars.find_first_not_of(" \t\r\n") != std::string_view::npos)
      return fail("text outside the root element");
    if (lt == std::string_view::npos) break;
    i = lt;
    if (s.substr(i, 5) == "<?xml") {
      if (i != 0) return fail("XML declaration not at the start");
      const std::size_t e = s.find("?>", i);
      if (e == s.npos) return fail("unterminated declaration");
      i = e + 2;
      continue;
    }
    if (s.substr(i, 4) == "<!--") {
      const std::size_t e = s.find("-->", i);
      if (e == s.npos) return fail("unterminated comment");
      i = e + 3;
      continue;
    }
    if (s.substr(i, 2) == "</") {
      std::size_t j = i + 2;
      while (j < s.size() && name_char(s[j])) ++j;
      const std::string name(s.substr(i + 2, j - i - 2));
      while (j < s.size() && std::isspace(static_cast<unsigned char>(s[j]))) ++j;
      if (j >= s.size() || s[j] != '>') return fail("malformed end tag");
      if (stack.empty() || r.elements[static_cast<std::size_t>(stack.back())].name != name)
        return fail("end tag </" + name + "> does not match");
      stack.pop_back();
      i = j + 1;
      continue;
    }
    // A start tag or an empty-element tag.
    std::size_t j = i + 1;
    while (j < s.size() && name_char(s[j])) ++j;
    element e;
    e.name = std::string(s.substr(i + 1, j - i - 1));
    if (e.name.empty()) return fail("empty tag name");
    e.parent = stack.empty() ? -1 : stack.back();
    if (stack.empty()) {
      if (root_seen) return fail("a second root element");
      root_seen = true;
    }
    bool empty_element = false;
    for (;;) {
      while (j < s.size() && std::isspace(static_cast<unsigned char>(s[j]))) ++j;
      if (j >= s.size()) return fail("unterminated tag");
      if (s[j] == '>') {
        ++j;
        break;
      }
      if (s.substr(j, 2) == "/>") {
        j += 2;
        empty_element = true;
        break;
      }
      const std::size_t a = j;
      while (j < s.size() && name_char(s[j])) ++j;
      const std::string attr(s.substr(a, j - a));
      if (attr.empty() || j >= s.size() || s[j] != '=') return fail("malformed attribute");
      ++j;
      if (j >= s.size() || (s[j] != '"' && s[j] != '\'')) return fail("unquoted attribute");
      const char q = s[j];
      const std::size_t end = s.find(q, j + 1);
      if (end == s.npos) return fail("unterminated attribute value");
      const std::string value(s.substr(j + 1, end - j - 1));
      if (value.find('<') != std::string::npos) return fail("'<' in an attribute value");
      if (!valid_references(value)) return fail("bad entity reference in an attribute");
      if (!e.attrs.emplace(attr, value).second) return fail("duplicate attribute " + attr);
      j = end + 1;
    }
    r.elements.push_back(std::move(e));
    if (!empty_element) stack.push_back(static_cast<int>(r.elements.size()) - 1);
    i = j;
  }
  if (!stack.empty())
    return fail("unclosed <" + r.elements[static_cast<std::size_t>(stack.back())].name + ">");
  if (!root_seen) return fail("no root element");
  return r;
}

std::size_t count_elements(const xml_result& x, std::string_view name) {
  std::size_t n = 0;
  for (const auto& e : x.elements) n += e.name == name;
  return n;
}

std::string attr_of(const element& e, const std::string& a) {
  const auto it = e.attrs.find(a);
  return it == e.attrs.end() ? std::string() : it->second;
}

void check_well_formed(const std::string& svg) {
  const xml_result x = parse_xml(svg);
  INFO(x.error);
  REQUIRE(x.error.empty());
  REQUIRE(!x.elements.empty());
  CHECK(x.elements[0].name == "svg");
  CHECK(attr_of(x.elements[0], "xmlns") == "http://www.w3.org/2000/svg");
  CHECK(svg.find("nan") == std::string::npos);  // no NaN coordinate leaked into the drawing
  CHECK(svg.find("inf") == std::string::npos);
}

}  // namespace

// ---- numbers -------------------------------------------------------------------------------

TEST_CASE("append_number: the shortest form reads back bit for bit (random bit patterns)") {
  std::mt19937_64 g(42);
  for (const double v : awkward) CHECK(same_bits(parse_double(rockdem::io::format_number(v)), v));
  for (int i = 0; i < 100000; ++i) {
    const double v = std::bit_cast<double>(g());
    if (!std::isfinite(v)) continue;
    const std::string s = rockdem::io::format_number(v);
    REQUIRE(same_bits(parse_double(s), v));
    REQUIRE(s.size() <= 24);
  }
  CHECK(rockdem::io::format_number(0.1) == "0.1");  // shortest, not 0.10000000000000001
  CHECK(rockdem::io::format_number(std::uint64_t{18446744073709551615u}) == "18446744073709551615");
  CHECK(rockdem::io::format_number(-7) == "-7");
}

// ---- CSV -----------------------------------------------------------------------------------

TEST_CASE("curve_csv: the header, and every field read back equal to the input") {
  const auto curve = sample_curve();
  const std::string csv = rockdem::io::curve_csv(curve);
  const auto l = lines(csv);
  REQUIRE(l.size() == curve.size() + 1);
  CHECK(l[0] ==
        "step,time_s,axial_strain,radial_strain,axial_stress_MPa,tensile_cracks,shear_cracks,"
        "ae_energy_J,platen_velocity_m_s,platen_displacement_m");
  CHECK(csv.back() == '\n');
  for (std::size_t i = 0; i < curve.size(); ++i) {
    const auto f = split(l[i + 1], ',');
    REQUIRE(f.size() == 10);
    const curve_point& p = curve[i];
    CHECK(parse_u64(f[0]) == p.step);
    CHECK(same_bits(parse_double(f[1]), p.time));
    CHECK(same_bits(parse_double(f[2]), p.axial_strain));
    CHECK(same_bits(parse_double(f[3]), p.radial_strain));
    // MPa: exactly the double Pa / 1e6; back in Pa within one rounding of the input (where
    // neither the quotient nor the product leaves the normal range, as no real stress does).
    const double mpa = parse_double(f[4]);
    CHECK(same_bits(mpa, p.axial_stress / 1e6));
    if (std::isnormal(mpa) && std::isfinite(mpa * 1e6))
      CHECK(std::abs(mpa * 1e6 - p.axial_stress) <= 2.3e-16 * std::abs(p.axial_stress));
    CHECK(parse_u64(f[5]) == p.tensile_cracks);
    CHECK(parse_u64(f[6]) == p.shear_cracks);
    CHECK(same_bits(parse_double(f[7]), p.ae_energy));
    CHECK(same_bits(parse_double(f[8]), p.platen_velocity));
    CHECK(same_bits(parse_double(f[9]), p.platen_displacement));
  }
  CHECK(rockdem::io::curve_csv({}) == rockdem::io::curve_csv_header);
}

TEST_CASE("cracks_csv: the header, mode and criterion words, fields read back") {
  auto cracks = sample_cracks(50, 1000);
  cracks[0].position = vec2(awkward[0], awkward[1]);
  cracks[0].sigma = -60e6;
  cracks[0].tau = 245e6;
  const auto l = lines(rockdem::io::cracks_csv(cracks));
  REQUIRE(l.size() == cracks.size() + 1);
  CHECK(l[0] == "step,time_s,x_m,y_m,mode,energy_J,sigma_MPa,tau_MPa,criterion");
  for (std::size_t i = 0; i < cracks.size(); ++i) {
    const auto f = split(l[i + 1], ',');
    REQUIRE(f.size() == 9);
    const crack& c = cracks[i];
    CHECK(parse_u64(f[0]) == c.step);
    CHECK(same_bits(parse_double(f[1]), c.time));
    CHECK(same_bits(parse_double(f[2]), c.position.x()));
    CHECK(same_bits(parse_double(f[3]), c.position.y()));
    CHECK(f[4] == (c.mode == crack_mode::tensile ? "tensile" : "shear"));
    CHECK(same_bits(parse_double(f[5]), c.energy));
    CHECK(same_bits(parse_double(f[6]), c.sigma / 1e6));
    CHECK(same_bits(parse_double(f[7]), c.tau / 1e6));
    CHECK(f[8] == (c.criterion == rockdem::bond::break_criterion::tension ? "tension" : "shear"));
  }
  CHECK(split(l[1], ',')[6] == "-60");
  CHECK(split(l[1], ',')[7] == "245");
}

TEST_CASE("local_strain_csv: step, stress and the nine regions; sizes must match") {
  const auto curve = sample_curve();
  std::vector<std::array<double, 9>> local(curve.size());
  for (std::size_t i = 0; i < local.size(); ++i)
    for (std::size_t k = 0; k < 9; ++k) local[i][k] = awkward[(i + k) % awkward.size()] * 1e-3;
  const auto l = lines(rockdem::io::local_strain_csv(curve, local));
  REQUIRE(l.size() == curve.size() + 1);
  CHECK(l[0] ==
        "step,axial_stress_MPa,region_1,region_2,region_3,region_4,region_5,region_6,region_7,"
        "region_8,region_9");
  for (std::size_t i = 0; i < curve.size(); ++i) {
    const auto f = split(l[i + 1], ',');
    REQUIRE(f.size() == 11);
    CHECK(parse_u64(f[0]) == curve[i].step);
    CHECK(same_bits(parse_double(f[1]), curve[i].axial_stress / 1e6));
    for (std::size_t k = 0; k < 9; ++k) CHECK(same_bits(parse_double(f[2 + k]), local[i][k]));
  }
  local.pop_back();
  CHECK_THROWS_AS(rockdem::io::local_strain_csv(curve, local), rockdem::parameter_error);
}

// ---- JSON ----------------------------------------------------------------------------------

TEST_CASE("json_text: escaping of quotes, backslashes and control characters; invalid UTF-8") {
  using rockdem::io::json;
  using rockdem::io::json_text;
  CHECK(json_text(json("a\"b\\c/\n\t\r\b\f\x01\x1f \xC3\xA9"), 0) ==
        R"("a\"b\\c/\n\t\r\b\f\u0001\u001f )"
        "\xC3\xA9\"");
  json k = json::object();
  k["we\"ird\nkey"] = "v";
  CHECK(json_text(k, 0) == R"({"we\"ird\nkey":"v"})");
  // A byte sequence that is not UTF-8 (a Latin-1 path) is written with U+FFFD, not refused.
  CHECK(json_text(json("caf\xE9"), 0) == "\"caf\xEF\xBF\xBD\"");
}

TEST_CASE("json_text: insertion order, nesting, non-finite as null, compact and indented") {
  using rockdem::io::json;
  json j = json::object();
  j["ucs_MPa"] = 195.47;
  j["count"] = std::uint64_t{9457};
  j["class_II"] = true;
  j["missing"] = nullptr;
  j["nan"] = std::numeric_limits<double>::quiet_NaN();
  j["inf"] = -std::numeric_limits<double>::infinity();
  j["strains"] = std::array<double, 3>{0.1, -2e-4, 3.0};
  json run = json::object();
  run["name"] = "axial";
  j["runs"] = json::array({run, json::array()});
  j["empty"] = json::object();
  j["a_last"] = -0.0;  // after "empty": the order is the insertion order, not the alphabet
  CHECK(rockdem::io::json_text(j, 0) ==
        R"({"ucs_MPa":195.47,"count":9457,"class_II":true,"missing":null,"nan":null,)"
        R"("inf":null,"strains":[0.1,-0.0002,3.0],"runs":[{"name":"axial"},[]],"empty":{},)"
        R"("a_last":-0.0})");
  CHECK(rockdem::io::json_text(j) == R"({
  "ucs_MPa": 195.47,
  "count": 9457,
  "class_II": true,
  "missing": null,
  "nan": null,
  "inf": null,
  "strains": [
    0.1,
    -0.0002,
    3.0
  ],
  "runs": [
    {
      "name": "axial"
    },
    []
  ],
  "empty": {},
  "a_last": -0.0
})");
}

TEST_CASE("json_text: doubles read back exactly (random bit patterns), integers exactly") {
  using rockdem::io::json;
  std::vector<double> values = awkward;
  std::mt19937_64 g(7);
  while (values.size() < 20000) {
    const double v = std::bit_cast<double>(g());
    if (std::isfinite(v)) values.push_back(v);
  }
  const std::string s = rockdem::io::json_text(json(values), 0);
  REQUIRE(s.front() == '[');
  REQUIRE(s.back() == ']');
  const auto f = split(std::string_view(s).substr(1, s.size() - 2), ',');
  REQUIRE(f.size() == values.size());
  for (std::size_t i = 0; i < f.size(); ++i) REQUIRE(same_bits(parse_double(f[i]), values[i]));
  const json back = json::parse(s);
  for (std::size_t i = 0; i < values.size(); ++i)
    REQUIRE(same_bits(back[i].get<double>(), values[i]));
  CHECK(rockdem::io::json_text(json(std::uint64_t{18446744073709551615u})) ==
        "18446744073709551615");
  CHECK(rockdem::io::json_text(json(std::int64_t{-9223372036854775807 - 1})) ==
        "-9223372036854775808");
}

TEST_CASE("io::json: misuse throws instead of writing bad JSON; write_json_file") {
  using rockdem::io::json;
  json a = json::array();
  CHECK_THROWS_AS(a["key"] = 1, json::type_error);  // a key in an array
  json o = json::object();
  CHECK_THROWS_AS(o.push_back(1), json::type_error);  // a value without a key in an object
  o["k"] = "v";
  const auto path = std::filesystem::temp_directory_path() /
                    ("rockdem-writers-" + std::to_string(std::random_device{}()) + ".json");
  rockdem::io::write_json_file(path, o);
  CHECK(rockdem::io::read_file(path) == "{\n  \"k\": \"v\"\n}\n");
  std::filesystem::remove(path);
}

// ---- SVG -----------------------------------------------------------------------------------

TEST_CASE("stress_strain_svg: well-formed, two curves, two peak dots, the UCS in the legend") {
  std::vector<curve_point> c;
  for (int i = 0; i <= 200; ++i) {
    curve_point p;
    p.step = static_cast<std::uint64_t>(i);
    const double t = i <= 150 ? i / 150.0 : 1.0 - (i - 150) / 100.0;
    p.axial_strain = 0.003 * t;
    p.radial_strain = -0.001 * t * (i <= 150 ? t : 1.5);
    p.axial_stress = (i <= 150 ? 195.47e6 * t : 195.47e6 * (1 - 1.5 * (1 - t)));
    c.push_back(p);
  }
  const std::string svg = rockdem::io::stress_strain_svg(c, "UCS <test> & \"quotes\"");
  check_well_formed(svg);
  const auto x = parse_xml(svg);
  CHECK(count_elements(x, "polyline") == 2);
  std::size_t dashed = 0, peak_dots = 0;
  for (const auto& e : x.elements) {
    if (e.name == "polyline" && !attr_of(e, "stroke-dasharray").empty()) ++dashed;
    if (e.name == "circle" && e.parent >= 0 &&
        attr_of(x.elements[static_cast<std::size_t>(e.parent)], "class") == "peak")
      ++peak_dots;
  }
  CHECK(dashed == 1);  // the radial strain
  CHECK(peak_dots == 2);
  CHECK(svg.find("UCS = 195.47 MPa") != std::string::npos);
  CHECK(svg.find("UCS &lt;test&gt; &amp; &quot;quotes&quot;") != std::string::npos);
  CHECK(svg.find("Strain (%)") != std::string::npos);

  check_well_formed(rockdem::io::stress_strain_svg({}, "empty"));
  check_well_formed(rockdem::io::stress_strain_svg({curve_point{}}, "one point"));
}

TEST_CASE("crack_map_svg: one circle per crack, in its panel and its mode's group") {
  const std::uint64_t split_step = 600;
  auto cracks = sample_cracks(700, 1000);
  cracks[0].step = split_step;  // "step <= split" is pre-peak
  cracks[1].step = split_step + 1;
  cracks[2].energy = 0;  // still drawn, as a dot
  std::array<std::array<std::size_t, 2>, 2> expected{};
  for (const auto& c : cracks)
    ++expected[c.step <= split_step ? 0 : 1][c.mode == crack_mode::tensile ? 0 : 1];

  std::vector<vec2> xp;
  std::vector<double> rp;
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 100; ++j) {
      xp.emplace_back(0.0006 + 0.00125 * i, 0.0006 + 0.0014 * j);
      rp.push_back(0.0005);
    }
  for (const bool particles : {false, true}) {
    CAPTURE(particles);
    const std::string svg =
        particles ? rockdem::io::crack_map_svg(cracks, 0.051, 0.143, split_step, "map", &xp, &rp)
                  : rockdem::io::crack_map_svg(cracks, 0.051, 0.143, split_step, "map");
    check_well_formed(svg);
    const auto x = parse_xml(svg);
    std::vector<int> panels;
    for (std::size_t i = 0; i < x.elements.size(); ++i)
      if (attr_of(x.elements[i], "class") == "panel") panels.push_back(static_cast<int>(i));
    REQUIRE(panels.size() == 2);
    std::array<std::array<std::size_t, 2>, 2> drawn{};
    std::size_t particle_circles = 0, crack_circles = 0;
    for (const auto& e : x.elements) {
      if (e.name != "circle" || e.parent < 0) continue;
      const element& g = x.elements[static_cast<std::size_t>(e.parent)];
      const std::string cls = attr_of(g, "class");
      if (cls == "particles") ++particle_circles;
      if (cls.rfind("cracks", 0) != 0) continue;
      ++crack_circles;
      const int panel = g.parent == panels[0] ? 0 : g.parent == panels[1] ? 1 : -1;
      REQUIRE(panel >= 0);
      ++drawn[static_cast<std::size_t>(panel)][cls == "cracks tensile" ? 0 : 1];
      CHECK(std::stod(attr_of(e, "r")) > 0);
    }
    CHECK(crack_circles == cracks.size());
    CHECK(drawn == expected);
    // The particles are drawn once and reused in both panels.
    CHECK(particle_circles == (particles ? xp.size() : 0));
    CHECK(count_elements(x, "use") == (particles ? 2u : 0u));
  }

  const std::string none = rockdem::io::crack_map_svg({}, 0.096, 0.096, 0, "no cracks");
  check_well_formed(none);
  CHECK(none.find("no cracks") != std::string::npos);
  CHECK_THROWS_AS(rockdem::io::crack_map_svg(cracks, 0.0, 0.143, 1, "bad"),
                  rockdem::parameter_error);
  rp.pop_back();
  CHECK_THROWS_AS(rockdem::io::crack_map_svg(cracks, 0.051, 0.143, 1, "bad", &xp, &rp),
                  rockdem::parameter_error);
  CHECK_THROWS_AS(rockdem::io::crack_map_svg(cracks, 0.051, 0.143, 1, "bad", &xp, nullptr),
                  rockdem::parameter_error);
}

TEST_CASE("local_strain_svg: nine labelled curves and the specimen's own, sizes must match") {
  std::vector<curve_point> c;
  std::vector<std::array<double, 9>> local;
  for (int i = 0; i <= 100; ++i) {
    curve_point p;
    p.axial_strain = 3e-5 * i;
    p.axial_stress = 65e9 * p.axial_strain;
    c.push_back(p);
    std::array<double, 9> a{};
    for (std::size_t k = 0; k < 9; ++k)
      a[k] = p.axial_strain * (0.9 + 0.025 * static_cast<double>(k));
    local.push_back(a);
  }
  const std::string svg = rockdem::io::local_strain_svg(c, local, "local");
  check_well_formed(svg);
  const auto x = parse_xml(svg);
  CHECK(count_elements(x, "polyline") == 10);
  std::size_t labels = 0;
  for (const auto& e : x.elements)
    if (e.name == "text" && e.parent >= 0 &&
        attr_of(x.elements[static_cast<std::size_t>(e.parent)], "class") == "region-labels")
      ++labels;
  CHECK(labels == 9);
  local.pop_back();
  CHECK_THROWS_AS(rockdem::io::local_strain_svg(c, local, "bad"), rockdem::parameter_error);
  check_well_formed(rockdem::io::local_strain_svg({}, {}, "empty"));
}

TEST_CASE("xy_svg: series, legend, log axes, non-finite and non-positive points skipped") {
  std::vector<rockdem::io::xy_series> s(3);
  for (std::size_t k = 0; k < s.size(); ++k) {
    s[k].name = "series " + std::to_string(k);
    for (int i = 0; i < 20; ++i) {
      s[k].x.push_back(std::pow(10.0, 0.3 * i - 2));
      s[k].y.push_back(std::pow(s[k].x.back(), -static_cast<double>(k + 1)));
    }
  }
  s[1].dashed = true;
  s[2].markers = true;
  s[2].y[5] = std::numeric_limits<double>::quiet_NaN();  // breaks the line in two
  s[2].y[6] = -1;                                        // not drawable on a log axis
  const std::string svg = rockdem::io::xy_svg(
      s, {"Error against wall time", "Wall time (s)", "Relative error", true, true});
  check_well_formed(svg);
  const auto x = parse_xml(svg);
  CHECK(count_elements(x, "polyline") == 4);
  std::size_t legend_texts = 0;
  for (const auto& e : x.elements)
    if (e.name == "text" && e.parent >= 0 &&
        attr_of(x.elements[static_cast<std::size_t>(e.parent)], "class") == "legend")
      ++legend_texts;
  CHECK(legend_texts == 3);
  check_well_formed(rockdem::io::xy_svg(s, {"linear", "x", "y"}));
  check_well_formed(rockdem::io::xy_svg({}, {"nothing", "x", "y", true, false}));
  s[0].y.pop_back();
  CHECK_THROWS_AS(rockdem::io::xy_svg(s, {"bad", "x", "y"}), rockdem::parameter_error);
}

// ---- VTK -----------------------------------------------------------------------------------

TEST_CASE("vtk_particles: header, point count, vertices and the optional arrays") {
  const std::vector<vec2> x = {{0.0, 0.0}, {awkward[0], awkward[1]}, {-1.5e-3, 2.0}};
  const std::vector<double> r = {3e-4, 6e-4, awkward[2]};
  const std::vector<vec2> v = {{1, 2}, {3, 4}, {5, 6}};
  const std::vector<double> theta = {0.1, 0.2, 0.3};
  const std::vector<int> broken = {0, 2, 5};

  const auto l = lines(rockdem::io::vtk_particles(x, r));
  REQUIRE(l.size() >= 6);
  CHECK(l[0] == "# vtk DataFile Version 3.0");
  CHECK(l[2] == "ASCII");
  CHECK(l[3] == "DATASET POLYDATA");
  CHECK(l[4] == "POINTS 3 double");
  const auto p1 = split(l[6], ' ');
  REQUIRE(p1.size() == 3);
  CHECK(same_bits(parse_double(p1[0]), x[1].x()));
  CHECK(same_bits(parse_double(p1[1]), x[1].y()));
  CHECK(p1[2] == "0");
  CHECK(l[8] == "VERTICES 3 6");
  CHECK(l[9] == "1 0");
  CHECK(l[11] == "1 2");
  CHECK(l[12] == "POINT_DATA 3");
  CHECK(l[13] == "SCALARS radius double 1");
  CHECK(l[14] == "LOOKUP_TABLE default");
  CHECK(same_bits(parse_double(l[17]), r[2]));
  CHECK(l.size() == 18);

  const std::string all = rockdem::io::vtk_particles(x, r, &v, &theta, &broken);
  CHECK(all.find("VECTORS velocity double\n1 2 0\n3 4 0\n5 6 0\n") != std::string::npos);
  CHECK(all.find("SCALARS rotation double 1\nLOOKUP_TABLE default\n0.1\n0.2\n0.3\n") !=
        std::string::npos);
  CHECK(all.find("SCALARS broken_bonds int 1\nLOOKUP_TABLE default\n0\n2\n5\n") !=
        std::string::npos);
  CHECK(lines(all).size() == 18 + 4 + 5 + 5);

  const std::vector<double> short_r = {1e-3};
  CHECK_THROWS_AS(rockdem::io::vtk_particles(x, short_r), rockdem::parameter_error);
  const std::vector<int> short_b = {1};
  CHECK_THROWS_AS(rockdem::io::vtk_particles(x, r, nullptr, nullptr, &short_b),
                  rockdem::parameter_error);
  CHECK(lines(rockdem::io::vtk_particles({}, {}))[4] == "POINTS 0 double");
}

TEST_CASE("vtk_bonds: one line cell per pair; indices are checked") {
  const std::vector<vec2> x = {{0, 0}, {1, 0}, {0, 1}, {1, 1}};
  const std::vector<std::pair<rockdem::index_t, rockdem::index_t>> pairs = {{0, 1}, {1, 3}, {0, 2}};
  const auto l = lines(rockdem::io::vtk_bonds(x, pairs));
  REQUIRE(l.size() == 4 + 1 + 4 + 1 + 3);
  CHECK(l[4] == "POINTS 4 double");
  CHECK(l[9] == "LINES 3 9");
  CHECK(l[10] == "2 0 1");
  CHECK(l[11] == "2 1 3");
  CHECK(l[12] == "2 0 2");
  const std::vector<std::pair<rockdem::index_t, rockdem::index_t>> bad = {{0, 4}};
  CHECK_THROWS_AS(rockdem::io::vtk_bonds(x, bad), rockdem::parameter_error);
  // Any record type through a getter, e.g. the cracks' particle pairs.
  const auto cracks = sample_cracks(3, 10);
  const auto via_getter = rockdem::io::vtk_bonds(x, cracks, [](const crack& c) {
    return std::pair{c.a, c.b};
  });
  CHECK(via_getter.find("LINES 3 9\n2 0 1\n2 1 2\n2 2 3\n") != std::string::npos);
}
