// Uses rockdem's file formats (target rockdem::io): a flat JSON config read back and a summary
// written, as a user's program would.
#include "rockdem/io/json.hpp"
#include "rockdem/io/options.hpp"

#include <string>
#include <variant>

int main() {
  const rockdem::io::json_object o = rockdem::io::parse_json_object(R"({"ratio": 0.25})");
  rockdem::io::json j = rockdem::io::json::object();
  j["ratio"] = std::get<double>(o.at(0).second);
  return rockdem::io::json_text(j, 0) == R"({"ratio":0.25})" ? 0 : 1;
}
