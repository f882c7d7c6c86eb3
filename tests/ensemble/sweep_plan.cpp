// The sweep file (ensemble/sweep_plan.hpp) and the local work queue (ensemble/work_queue.hpp):
// the cartesian product in its order, the compact form against its JSON object form, common
// options and their overrides, names, costs, flags; every refusal names the member at fault. The
// queue runs each task once, hands out the longest first, and gives the results by index.
#include <rockdem/ensemble/sweep_plan.hpp>
#include <rockdem/ensemble/work_queue.hpp>

#include <doctest/doctest.h>

#include <atomic>
#include <cmath>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using rockdem::parameter_error;
using rockdem::ensemble::parse_sweep;
using rockdem::ensemble::run_flags;
using rockdem::ensemble::sweep_run;

std::string refusal(const std::string& text) {
  try {
    parse_sweep(text, "f.json");
  } catch (const parameter_error& e) {
    return e.what();
  }
  return "accepted";
}

}  // namespace

TEST_CASE("a grid is the cartesian product, the first factor varying slowest") {
  const auto runs = parse_sweep(
      R"({"program": "paper_ucs", "options": {"particles": 500},
          "grid": "seed 1-3 x control {axial, radial}"})",
      "f.json");
  REQUIRE(runs.size() == 6);
  const char* control[] = {"axial", "radial"};
  for (std::size_t k = 0; k < 6; ++k) {
    CHECK(runs[k].program == "paper_ucs");
    CHECK(runs[k].options["particles"] == 500);
    CHECK(runs[k].options["seed"] == static_cast<std::int64_t>(1 + k / 2));
    CHECK(runs[k].options["control"] == control[k % 2]);
    // particles^1.5 without a cost of its own.
    CHECK(runs[k].cost == doctest::Approx(std::pow(500.0, 1.5)));
  }
  CHECK(runs[0].name == "paper_ucs_seed-1_control-axial");
  CHECK(runs[5].name == "paper_ucs_seed-3_control-radial");
  const std::vector<std::string> flags = run_flags(runs[3]);
  CHECK(flags == std::vector<std::string>{"--particles=500", "--seed=2", "--control=radial"});
}

TEST_CASE("the compact form and the object form give the same runs") {
  const auto a = parse_sweep(
      R"({"program": "paper_ucs", "grid": "seed 4-5 x bond_shear_strength_MPa {60, 122.5}"})", "a");
  const auto b = parse_sweep(
      R"({"program": "paper_ucs",
          "grid": {"seed": "4-5", "bond_shear_strength_MPa": [60, 122.5]}})",
      "b");
  REQUIRE(a.size() == 4);
  REQUIRE(b.size() == 4);
  for (std::size_t k = 0; k < 4; ++k) {
    CHECK(a[k].options == b[k].options);
    CHECK(a[k].name == b[k].name);
  }
  // A real keeps its shortest round-trip digits in the flags.
  CHECK(run_flags(a[1]).back() == "--bond_shear_strength_MPa=122.5");
  // parse_sweep_grid is the command line's compact form.
  rockdem::io::json common = rockdem::io::json::object();
  const auto c = rockdem::ensemble::parse_sweep_grid(
      "paper_ucs", common, "seed 4-5 x bond_shear_strength_MPa {60, 122.5}");
  REQUIRE(c.size() == 4);
  CHECK(c[3].options == a[3].options);
}

TEST_CASE("runs after the grid: their own program, options over the common ones, and cost") {
  const auto runs = parse_sweep(
      R"({"program": "paper_ucs", "options": {"particles": 800, "seed": 1},
          "grid": "control {axial, radial}",
          "runs": [{"program": "paper_brazilian", "seed": 7, "cost": 2.5},
                   {"particles": 100}]})",
      "f.json");
  REQUIRE(runs.size() == 4);
  CHECK(runs[2].program == "paper_brazilian");
  CHECK(runs[2].options["seed"] == 7);
  CHECK(runs[2].options["particles"] == 800);
  CHECK(!runs[2].options.contains("cost"));
  CHECK(runs[2].cost == 2.5);
  CHECK(runs[3].program == "paper_ucs");
  CHECK(runs[3].options["particles"] == 100);
  CHECK(runs[3].cost == doctest::Approx(1000.0));
  // Names hold what differs: control (absent in two runs), seed, particles.
  CHECK(runs[0].name == "paper_ucs_particles-800_seed-1_control-axial");
  CHECK(runs[2].name == "paper_brazilian_particles-800_seed-7");
  CHECK(runs[3].name == "paper_ucs_particles-100_seed-1");
}

TEST_CASE("a name that would be long is a hash of the program and options") {
  const auto runs = parse_sweep(
      R"({"program": "paper_ucs", "grid":
          "particle_youngs_modulus_GPa {100, 110} x particle_poissons_ratio {0.1, 0.2} x bond_tensile_strength_MPa {50, 60} x bond_shear_strength_MPa {200, 300}"})",
      "f.json");
  REQUIRE(runs.size() == 16);
  for (const sweep_run& r : runs) {
    CHECK(r.name.size() == std::string("paper_ucs_").size() + 16);
    CHECK(r.name.rfind("paper_ucs_", 0) == 0);
  }
  CHECK(runs[0].name != runs[1].name);
}

TEST_CASE("bad sweep files are refused with the member at fault") {
  CHECK(refusal("{\"program\": \"paper_ucs\", \"grid\": ").find("f.json: not valid JSON") == 0);
  CHECK(refusal("[1, 2]") == "f.json: a sweep file holds one JSON object");
  CHECK(refusal(R"({"program": "paper_ucs"})").find("names no runs") != std::string::npos);
  CHECK(refusal(R"({"program": "paper_ucs", "runs": []})").find("names no runs") !=
        std::string::npos);
  CHECK(
      refusal(R"({"program": "paper_ucs", "grids": "seed 1-2"})").find("unknown member 'grids'") !=
      std::string::npos);
  CHECK(refusal(R"({"program": "ucs", "grid": "seed 1-2"})").find("'ucs' is not one of") !=
        std::string::npos);
  CHECK(refusal(R"({"grid": "seed 1-2"})").find("no program") != std::string::npos);
  CHECK(refusal(R"({"program": "paper_ucs", "grid": "seed 3-1"})").find("runs backwards") !=
        std::string::npos);
  CHECK(
      refusal(R"({"program": "paper_ucs", "grid": "seed"})").find("is not a factor NAME VALUES") !=
      std::string::npos);
  CHECK(refusal(R"({"program": "paper_ucs", "grid": "seed {1, 2"})").find("must end with '}'") !=
        std::string::npos);
  CHECK(refusal(R"({"program": "paper_ucs", "grid": "seed {}"})").find("empty list") !=
        std::string::npos);
  CHECK(refusal(R"({"program": "paper_ucs", "grid": "seed 1-2 x seed 3"})")
            .find("factor 'seed' given twice") != std::string::npos);
  CHECK(refusal(R"({"program": "paper_ucs", "grid": {"seed": true}})").find("f.json.grid.seed") !=
        std::string::npos);
  // A factor name with a control character is refused by its name, quoted on one line.
  CHECK(refusal(R"({"program": "paper_ucs", "grid": {"max\trials": "{}"}})") ==
        "f.json.grid: 'max\\trials' is not an option name ([A-Za-z0-9_]+)");
  CHECK(refusal(R"({"program": "paper_ucs", "grid": "seed 1-2", "options": {"out": "x"}})")
            .find("f.json.options.out: set by the sweep") != std::string::npos);
  CHECK(refusal(R"({"program": "paper_ucs", "runs": [{"seed": [1]}]})")
            .find("f.json.runs[0].seed: an option's value must be a number or a string") !=
        std::string::npos);
  CHECK(refusal(R"({"program": "paper_ucs", "runs": [{"seed": 1, "cost": -1}]})")
            .find("f.json.runs[0].cost: must be a number in (0, inf)") != std::string::npos);
  CHECK(refusal(R"({"program": "paper_ucs", "runs": [{"seed": 1}, {"seed": 2}, {"seed": 1}]})")
            .find("runs 1 and 3 are the same") != std::string::npos);
  CHECK(refusal(R"({"program": "paper_ucs", "grid": "seed 1-200000"})").find("more than 100000") !=
        std::string::npos);
  CHECK(refusal(R"({"program": "paper_ucs", "grid": "seed 1-1000 x control 1-101"})")
            .find("more than 100000 runs") != std::string::npos);
  // A small file cannot make the runs hold gigabytes: 1,000 runs, each with a copy of a common
  // option of 100 kB, are 100 MB, over the 64 MiB bound.
  const std::string big(100'000, 'a');
  CHECK(refusal(R"({"program": "paper_ucs", "options": {"note": ")" + big +
                R"("}, "grid": "seed 1-1000"})")
            .find("f.json.grid: the runs hold more than 64 MiB of option names and values (after "
                  "671 runs") == 0);
  CHECK(refusal(R"({"program": "paper_ucs", "options": {"note": ")" + big +
                R"("}, "grid": "seed 1-600"})") == "accepted");
}

TEST_CASE("run_local: every task once, the longest first, results by index") {
  const std::vector<double> cost = {1, 5, 3, 5, 0.5};
  const std::vector<std::size_t> order = rockdem::ensemble::longest_first(cost);
  CHECK(order == std::vector<std::size_t>{1, 3, 2, 0, 4});
  for (unsigned jobs : {1u, 2u, 4u, 9u}) {
    std::mutex m;
    std::vector<std::size_t> started, done;
    std::vector<std::atomic<int>> runs(5);
    const auto results = rockdem::ensemble::run_local(
        5, order, jobs,
        [&](std::size_t i) {
          {
            const std::lock_guard lock(m);
            started.push_back(i);
          }
          ++runs[i];
          return std::to_string(i * 7);
        },
        [&](std::size_t i, const std::string& r) {
          CHECK(r == std::to_string(i * 7));
          done.push_back(i);  // the calling thread alone
        });
    for (std::size_t i = 0; i < 5; ++i) {
      CHECK(runs[i] == 1);
      CHECK(results[i] == std::to_string(i * 7));
    }
    CHECK(done.size() == 5);
    if (jobs == 1) CHECK(started == order);
  }
}

TEST_CASE("run_local: a task that throws stops the handing out and is rethrown") {
  std::atomic<int> ran{0};
  const std::vector<std::size_t> order = {0, 1, 2, 3, 4, 5, 6, 7};
  CHECK_THROWS_WITH_AS(rockdem::ensemble::run_local(
                           8, order, 1,
                           [&](std::size_t i) -> std::string {
                             ++ran;
                             if (i == 2) throw std::runtime_error("task 2 failed");
                             return "";
                           },
                           [](std::size_t, const std::string&) {}),
                       "task 2 failed", std::runtime_error);
  CHECK(ran == 3);  // one at a time: nothing after the failure starts
  CHECK_THROWS_AS(
      rockdem::ensemble::run_local(
          2, {0, 0}, 1, [](std::size_t) { return ""; }, [](std::size_t, const std::string&) {}),
      std::invalid_argument);
}
