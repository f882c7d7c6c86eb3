// Tests of the time-series writers (io/pvd.hpp, io::vtk_cracks in io/vtk.hpp): a .pvd lists its
// files with their times in the order given, escaped, and refuses a series that is not one; the
// crack file has one point per crack, and every position and array parsed back (a small reader of
// legacy VTK POLYDATA below) is the value written, bit for bit.
#include "rockdem/io/atomic_file.hpp"
#include "rockdem/io/pvd.hpp"
#include "rockdem/io/vtk.hpp"

#include <doctest/doctest.h>
#include <unistd.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <map>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace {

using rockdem::vec2;
using rockdem::bond::break_criterion;
using rockdem::bond::crack;
using rockdem::bond::crack_mode;

double to_double(const std::string& s) {
  double v = std::numeric_limits<double>::quiet_NaN();
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  REQUIRE(ec == std::errc());
  REQUIRE(p == s.data() + s.size());
  return v;
}

// The DataSet entries of a .pvd, in file order: (timestep, file) as written.
std::vector<std::pair<std::string, std::string>> datasets(const std::string& pvd) {
  std::vector<std::pair<std::string, std::string>> out;
  const std::regex re(R"re(<DataSet timestep="([^"]*)" group="" part="0" file="([^"]*)"/>)re");
  for (auto it = std::sregex_iterator(pvd.begin(), pvd.end(), re); it != std::sregex_iterator();
       ++it)
    out.emplace_back((*it)[1].str(), (*it)[2].str());
  return out;
}

// A legacy VTK POLYDATA of points and vertices, read back: the points and every POINT_DATA
// array (SCALARS name type 1 with the default lookup table).
struct polydata {
  std::string title;
  std::vector<vec2> points;
  std::vector<std::size_t> vertices;
  std::map<std::string, std::vector<double>> arrays;
  std::map<std::string, std::string> types;
};

polydata read_polydata(const std::string& text) {
  std::istringstream in(text);
  polydata d;
  std::string line, word;
  std::getline(in, line);
  REQUIRE(line == "# vtk DataFile Version 3.0");
  std::getline(in, d.title);
  std::getline(in, line);
  REQUIRE(line == "ASCII");
  std::getline(in, line);
  REQUIRE(line == "DATASET POLYDATA");
  std::size_t n = 0, cells = 0, ints = 0;
  in >> word >> n >> line;
  REQUIRE(word == "POINTS");
  REQUIRE(line == "double");
  for (std::size_t i = 0; i < n; ++i) {
    std::string x, y, z;
    in >> x >> y >> z;
    REQUIRE(z == "0");
    d.points.emplace_back(to_double(x), to_double(y));
  }
  in >> word >> cells >> ints;
  REQUIRE(word == "VERTICES");
  REQUIRE(ints == 2 * cells);
  for (std::size_t k = 0; k < cells; ++k) {
    std::size_t one = 0, i = 0;
    in >> one >> i;
    REQUIRE(one == 1);
    d.vertices.push_back(i);
  }
  std::size_t m = 0;
  in >> word >> m;
  REQUIRE(word == "POINT_DATA");
  REQUIRE(m == n);
  while (in >> word) {
    REQUIRE(word == "SCALARS");
    std::string name, type, lut, table;
    int components = 0;
    in >> name >> type >> components >> lut >> table;
    REQUIRE(components == 1);
    REQUIRE(lut == "LOOKUP_TABLE");
    REQUIRE(table == "default");
    d.types[name] = type;
    auto& a = d.arrays[name];
    for (std::size_t i = 0; i < n; ++i) {
      std::string v;
      in >> v;
      a.push_back(to_double(v));
    }
  }
  return d;
}

std::vector<crack> random_cracks(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<crack> out;
  double t = 0;
  for (std::size_t k = 0; k < n; ++k) {
    crack c;
    t += 1e-7 * (1.5 + u(g));
    c.time = t;
    c.step = 10 * k + 3;
    c.position = vec2(0.051 * (0.5 + 0.5 * u(g)), 0.143 * (0.5 + 0.5 * u(g)));
    c.a = static_cast<rockdem::index_t>(k);
    c.b = static_cast<rockdem::index_t>(k + 1);
    c.mode = u(g) < 0 ? crack_mode::tensile : crack_mode::shear;
    c.criterion = u(g) < 0 ? break_criterion::tension : break_criterion::shear;
    c.sigma = 6e7 * u(g);
    c.tau = 2.45e8 * u(g);
    c.energy = 1e-3 * (1 + u(g));
    out.push_back(c);
  }
  return out;
}

}  // namespace

TEST_CASE("pvd_collection: every file with its time, in the order given") {
  const std::vector<rockdem::io::pvd_entry> e{
      {0.0, "particles_0000.vtk"}, {1.25e-4, "particles_0001.vtk"}, {0.1 + 0.2, "a&b<\"c\">'.vtk"}};
  const std::string text = rockdem::io::pvd_collection(e);
  CHECK(text.starts_with("<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">"));
  CHECK(text.ends_with("  </Collection>\n</VTKFile>\n"));
  const auto d = datasets(text);
  REQUIRE(d.size() == e.size());
  for (std::size_t k = 0; k < e.size(); ++k) CHECK(to_double(d[k].first) == e[k].time);  // exact
  CHECK(d[0].second == "particles_0000.vtk");
  CHECK(d[1].second == "particles_0001.vtk");
  CHECK(d[2].second == "a&amp;b&lt;&quot;c&quot;&gt;&apos;.vtk");
  // No entries: an empty collection, still a valid file.
  CHECK(datasets(rockdem::io::pvd_collection({})).empty());
}

TEST_CASE("pvd_collection: refuses what is not a time series") {
  using rockdem::parameter_error;
  using rockdem::io::pvd_collection;
  CHECK_THROWS_AS(pvd_collection({{1.0, "a.vtk"}, {1.0, "b.vtk"}}), parameter_error);
  CHECK_THROWS_AS(pvd_collection({{2.0, "a.vtk"}, {1.0, "b.vtk"}}), parameter_error);
  CHECK_THROWS_AS(pvd_collection({{std::nan(""), "a.vtk"}}), parameter_error);
  CHECK_THROWS_AS(pvd_collection({{INFINITY, "a.vtk"}}), parameter_error);
  CHECK_THROWS_AS(pvd_collection({{0.0, ""}}), parameter_error);
  CHECK_THROWS_AS(pvd_collection({{0.0, "a\n.vtk"}}), parameter_error);
  CHECK_THROWS_WITH_AS(pvd_collection({{0.0, "a.vtk"}, {0.0, "b.vtk"}}),
                       doctest::Contains("pvd entry 1"), parameter_error);
}

TEST_CASE("write_pvd: the collection on disk, replaced whole") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("rockdem-pvd-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path file = dir / "particles.pvd";
  std::vector<rockdem::io::pvd_entry> e;
  for (std::size_t k = 0; k < 3; ++k)
    e.push_back({1e-5 * static_cast<double>(k), rockdem::io::series_file_name("particles", k)});
  rockdem::io::write_pvd(file, e);
  CHECK(rockdem::io::read_file(file, 1 << 20) == rockdem::io::pvd_collection(e));
  e.push_back({1.0, "particles_0003.vtk"});
  rockdem::io::write_pvd(file, e);
  const auto d = datasets(rockdem::io::read_file(file, 1 << 20));
  REQUIRE(d.size() == 4);
  CHECK(d[3].second == "particles_0003.vtk");
  fs::remove_all(dir);
}

TEST_CASE("series_file_name: four digits or more") {
  using rockdem::io::series_file_name;
  CHECK(series_file_name("particles", 0) == "particles_0000.vtk");
  CHECK(series_file_name("cracks", 42) == "cracks_0042.vtk");
  CHECK(series_file_name("cracks", 12345) == "cracks_12345.vtk");
}

TEST_CASE("vtk_cracks: one point per crack, every field read back exactly") {
  for (const std::size_t n : {std::size_t{0}, std::size_t{1}, std::size_t{257}}) {
    CAPTURE(n);
    const std::vector<crack> cracks = random_cracks(n, 7 + n);
    const polydata d = read_polydata(rockdem::io::vtk_cracks(cracks));
    CHECK(d.title == "rockdem cracks");
    REQUIRE(d.points.size() == n);
    REQUIRE(d.vertices.size() == n);
    for (const char* name : {"time", "step", "mode", "criterion", "sigma", "tau", "energy"})
      REQUIRE(d.arrays.at(name).size() == n);
    CHECK(d.types.at("mode") == "int");
    CHECK(d.types.at("criterion") == "int");
    CHECK(d.types.at("energy") == "double");
    std::size_t tensile = 0;
    for (std::size_t k = 0; k < n; ++k) {
      const crack& c = cracks[k];
      CHECK(d.vertices[k] == k);
      CHECK(d.points[k] == c.position);
      CHECK(d.arrays.at("time")[k] == c.time);
      CHECK(d.arrays.at("step")[k] == static_cast<double>(c.step));
      CHECK(d.arrays.at("mode")[k] == (c.mode == crack_mode::tensile ? 0 : 1));
      CHECK(d.arrays.at("criterion")[k] == (c.criterion == break_criterion::tension ? 0 : 1));
      CHECK(d.arrays.at("sigma")[k] == c.sigma);
      CHECK(d.arrays.at("tau")[k] == c.tau);
      CHECK(d.arrays.at("energy")[k] == c.energy);
      tensile += c.mode == crack_mode::tensile;
    }
    std::size_t zeros = 0;
    for (const double m : d.arrays.at("mode")) zeros += m == 0;
    CHECK(zeros == tensile);
  }
}
