// The umbrella header in two translation units (this one and all_headers_2.cpp), linked into the
// one executable static.all_headers: a function or variable defined in a header without `inline`
// is then a duplicate symbol and the link fails. The build also compiles every public header on
// its own (generated sources, see tests/CMakeLists.txt), so a header that is not self-contained
// fails to compile.
#include <rockdem/rockdem.hpp>

// The umbrella is the engine and the laws, on Eigen and the standard library: the file formats
// (io/*.hpp, target rockdem::io with nlohmann_json) are included on their own.
#ifdef INCLUDE_NLOHMANN_JSON_HPP_
#error "rockdem/rockdem.hpp includes nlohmann/json.hpp: io headers are not for the umbrella"
#endif

#include <doctest/doctest.h>

namespace rockdem_test {
rockdem::vec2 perp_in_second_translation_unit(const rockdem::vec2& v);
}

TEST_CASE("the umbrella header links from two translation units") {
  const rockdem::vec2 v(1.0, 0.0);
  CHECK(rockdem_test::perp_in_second_translation_unit(v) == rockdem::perp(v));
}
