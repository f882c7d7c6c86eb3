#pragma once
/// @file
/// @brief A sweep: the list of runs of an ensemble, read from a JSON sweep file or from the
/// compact cartesian form, checked as a whole before any run starts. A run is a program of
/// examples/ and its options; its result is the program's output directory.
///
/// The sweep file (every member optional but one of `grid` and `runs`):
/// @code
///   {
///     "program": "paper_ucs",
///     "options": {"particles": 500, "control": "axial"},
///     "grid": "seed 1-10 x bond_shear_strength_MPa {60, 120, 245}",
///     "runs": [{"program": "paper_brazilian", "seed": 1}, {"seed": 2, "cost": 3}]
///   }
/// @endcode
///  - `program`: the program of every run that does not name its own;
///  - `options`: options of every run (a run's own override them);
///  - `grid`: the cartesian product of its factors, the first varying slowest: the compact form
///    (`NAME VALUES` factors joined by ` x `; VALUES an integer range `1-10`, a list
///    `{1, 2.5, axial}` or one value), or an object whose members are lists or the same VALUES
///    text (`{"seed": "1-10", "control": ["axial", "radial"]}`);
///  - `runs`: runs one by one, after the grid's; `program` and `cost` are not options.
///
/// A run's `cost` (optional, > 0) is its expected length relative to the others, for handing
/// out the longest first; without it a run costs particles^1.5 (the steps of a test at a given
/// strain rate grow as the square root of the particle count, the work of a step as the count),
/// with the programs' default 2000 particles where `particles` is not given.

#include "rockdem/core/error.hpp"
#include "rockdem/io/atomic_file.hpp"
#include "rockdem/io/json.hpp"
#include "rockdem/io/number.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace rockdem::ensemble {

/// @brief The programs a sweep can run: those whose outputs depend on their options alone
/// (their wall-clock facts go to timing.json) and that take --out.
inline constexpr std::array<std::string_view, 4> sweep_programs = {"paper_ucs", "paper_brazilian",
                                                                   "paper_tension", "calibrate"};

/// @brief The most runs one sweep may hold.
inline constexpr std::size_t max_sweep_runs = 100'000;

/// @brief The most bytes of option names and values the runs of one sweep may hold together
/// (each run holds its own copy of the common options and of its grid values): 64 MiB, so that
/// a small file cannot ask for gigabytes.
inline constexpr std::size_t max_sweep_option_bytes = std::size_t{64} << 20;

/// @brief One run: a program, its options (scalars, in the order given) and its expected cost.
struct sweep_run {
  std::string program;
  io::json options = io::json::object();
  double cost = 0;
  std::string name;  ///< its directory under OUT/runs/, unique in the sweep
};

namespace detail::sweep {

[[noreturn]] inline void fail(const std::string& where, const std::string& why) {
  throw parameter_error(where + ": " + why);
}

inline bool is_name(std::string_view s) {
  if (s.empty()) return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
  });
}

inline std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

// One list item of the compact form: an integer, a real or a bare word.
inline io::json item(std::string_view t, const std::string& where) {
  t = trim(t);
  if (t.empty()) fail(where, "empty value");
  std::int64_t i = 0;
  if (auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), i);
      ec == std::errc{} && p == t.data() + t.size())
    return i;
  double d = 0;
  if (auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), d);
      ec == std::errc{} && p == t.data() + t.size()) {
    if (!std::isfinite(d)) fail(where, "'" + std::string(t) + "' is not a finite number");
    return d;
  }
  const bool word = std::all_of(t.begin(), t.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '-' ||
           c == '/' || c == '+';
  });
  if (!word) fail(where, "'" + io::detail::printable(t) + "' is neither a number nor a word");
  return std::string(t);
}

// VALUES of the compact form: "a-b" (integers, a <= b), "{v, w, ...}" or one value.
inline std::vector<io::json> values(std::string_view t, const std::string& where) {
  t = trim(t);
  std::vector<io::json> out;
  if (!t.empty() && t.front() == '{') {
    if (t.back() != '}') fail(where, "a list opened with '{' must end with '}'");
    std::string_view body = t.substr(1, t.size() - 2);
    if (trim(body).empty()) fail(where, "empty list");
    while (true) {
      const auto comma = body.find(',');
      out.push_back(item(body.substr(0, comma), where));
      if (comma == std::string_view::npos) break;
      body.remove_prefix(comma + 1);
    }
    return out;
  }
  if (const auto dash = t.find('-'); dash != std::string_view::npos && dash > 0) {
    std::int64_t a = 0, b = 0;
    const std::string_view lo = t.substr(0, dash), hi = t.substr(dash + 1);
    const auto ra = std::from_chars(lo.data(), lo.data() + lo.size(), a);
    const auto rb = std::from_chars(hi.data(), hi.data() + hi.size(), b);
    if (ra.ec == std::errc{} && ra.ptr == lo.data() + lo.size() && rb.ec == std::errc{} &&
        rb.ptr == hi.data() + hi.size()) {
      if (b < a) fail(where, "range " + std::string(t) + " runs backwards");
      if (static_cast<std::uint64_t>(b - a) >= max_sweep_runs)
        fail(where, "range " + std::string(t) + " holds more than " +
                        std::to_string(max_sweep_runs) + " values");
      for (std::int64_t v = a; v <= b; ++v) out.emplace_back(v);
      return out;
    }
  }
  out.push_back(item(t, where));
  return out;
}

inline void check_scalar(const io::json& v, const std::string& where) {
  if (!(v.is_number() || v.is_string()))
    fail(where, "an option's value must be a number or a string");
  if (v.is_number_float() && !std::isfinite(v.get<double>()))
    fail(where, "an option's value must be finite");
  if (v.is_string() && v.get<std::string>().empty()) fail(where, "empty text value");
}

inline void check_option(const std::string& key, const io::json& v, const std::string& where) {
  if (!is_name(key))
    fail(where, "'" + io::detail::printable(key) + "' is not an option name ([A-Za-z0-9_]+)");
  if (key == "out" || key == "resume" || key == "config")
    fail(where + "." + key, "set by the sweep for each run (not an option of a sweep's run)");
  check_scalar(v, where + "." + key);
}

inline std::vector<std::pair<std::string, std::vector<io::json>>> grid_factors(
    const io::json& g, const std::string& where) {
  std::vector<std::pair<std::string, std::vector<io::json>>> f;
  if (g.is_string()) {
    std::string_view t = g.get_ref<const std::string&>();
    // Factors are separated by an 'x' standing alone between blanks.
    std::vector<std::string_view> parts;
    std::size_t start = 0;
    for (std::size_t k = 0; k + 2 < t.size(); ++k)
      if (std::isspace(static_cast<unsigned char>(t[k])) && t[k + 1] == 'x' &&
          std::isspace(static_cast<unsigned char>(t[k + 2]))) {
        parts.push_back(t.substr(start, k - start));
        start = k + 2;
      }
    parts.push_back(t.substr(start));
    for (std::string_view p : parts) {
      p = trim(p);
      const auto sp = std::find_if(
          p.begin(), p.end(), [](char c) { return std::isspace(static_cast<unsigned char>(c)); });
      const std::string name(p.begin(), sp);
      const std::string_view rest(sp, p.end());
      if (!is_name(name) || trim(rest).empty())
        fail(where, "'" + io::detail::printable(p) +
                        "' is not a factor NAME VALUES (e.g. 'seed 1-10' or 'control {axial, "
                        "radial}')");
      std::string w = where;
      ((w += " (") += name) += ")";
      f.emplace_back(name, values(rest, w));
    }
  } else if (g.is_object()) {
    for (const auto& [k, v] : g.items()) {
      // The name is checked first: a message built on it must stay one printable line.
      if (!is_name(k))
        fail(where, "'" + io::detail::printable(k) + "' is not an option name ([A-Za-z0-9_]+)");
      std::string w = where;
      (w += ".") += k;
      if (v.is_array()) {
        if (v.empty()) fail(w, "empty list");
        std::vector<io::json> vs(v.begin(), v.end());
        f.emplace_back(k, std::move(vs));
      } else if (v.is_string()) {
        f.emplace_back(k, values(v.get_ref<const std::string&>(), w));
      } else {
        fail(w, "a factor's values must be a list or a VALUES text such as \"1-10\"");
      }
    }
    if (f.empty()) fail(where, "no factors");
  } else {
    fail(where, "must be a text such as \"seed 1-10 x control {axial, radial}\" or an object");
  }
  std::set<std::string> seen;
  for (const auto& [k, vs] : f) {
    if (!seen.insert(k).second) fail(where, "factor '" + k + "' given twice");
    for (const io::json& v : vs) check_option(k, v, where);
  }
  return f;
}

inline std::string flag_value(const io::json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number_integer()) return v.dump();
  return io::format_number(v.get<double>());
}

// The bytes a run's options hold: each name, and each value's text (a number counts 24).
inline std::size_t bytes_of(const io::json& options) {
  std::size_t n = 0;
  for (const auto& [k, v] : options.items())
    n += k.size() + (v.is_string() ? v.get_ref<const std::string&>().size() : 24);
  return n;
}

// 64-bit FNV-1a, for names that must be short.
inline std::uint64_t fnv1a(std::string_view s) {
  std::uint64_t h = 1469598103934665603ull;
  for (const char c : s) h = (h ^ static_cast<unsigned char>(c)) * 1099511628211ull;
  return h;
}

}  // namespace detail::sweep

/// @brief The command-line flags of a run (`--name=value`, in the order given), after which the
/// sweep adds `--out DIR`.
inline std::vector<std::string> run_flags(const sweep_run& r) {
  std::vector<std::string> f;
  for (const auto& [k, v] : r.options.items())
    f.push_back("--" + k + "=" + detail::sweep::flag_value(v));
  return f;
}

/// @brief Read a sweep from the JSON text of a sweep file (see the file comment); `source` names
/// it in messages. Every run is checked here: its program one of sweep_programs, its options
/// scalars with names, no two runs the same. Names follow the options that differ between runs
/// (`paper_ucs_seed-3_control-axial`), or a hash where those would be long or clash.
/// @throws parameter_error naming the member at fault.
inline std::vector<sweep_run> parse_sweep(std::string_view text, const std::string& source) {
  namespace d = detail::sweep;
  io::json spec;
  try {
    spec = io::json::parse(text);
  } catch (const io::json::exception& e) {
    d::fail(source, "not valid JSON (" + io::detail::printable(e.what()) + ")");
  }
  if (!spec.is_object()) d::fail(source, "a sweep file holds one JSON object");
  for (const auto& [k, v] : spec.items())
    if (k != "program" && k != "options" && k != "grid" && k != "runs")
      d::fail(source,
              "unknown member '" + io::detail::printable(k) + "' (program, options, grid, runs)");
  std::string program;
  if (spec.contains("program")) {
    if (!spec["program"].is_string()) d::fail(source + ".program", "must be a program name");
    program = spec["program"].get<std::string>();
  }
  io::json common = io::json::object();
  if (spec.contains("options")) {
    if (!spec["options"].is_object()) d::fail(source + ".options", "must be an object");
    for (const auto& [k, v] : spec["options"].items()) {
      d::check_option(k, v, source + ".options");
      common[k] = v;
    }
  }
  if (!spec.contains("grid") && !spec.contains("runs"))
    d::fail(source, "names no runs (give 'grid', 'runs' or both)");

  std::vector<sweep_run> runs;
  std::size_t option_bytes = 0;
  const auto add = [&](std::string prog, io::json opts, double cost, const std::string& where) {
    if (prog.empty()) d::fail(where, "no program (give 'program' in the file or in the run)");
    if (std::find(sweep_programs.begin(), sweep_programs.end(), prog) == sweep_programs.end())
      d::fail(where, "program '" + io::detail::printable(prog) +
                         "' is not one of paper_ucs, paper_brazilian, paper_tension, calibrate");
    if (runs.size() >= max_sweep_runs)
      d::fail(source, "more than " + std::to_string(max_sweep_runs) + " runs");
    sweep_run r;
    r.program = std::move(prog);
    r.options = common;
    for (const auto& [k, v] : opts.items()) r.options[k] = v;
    option_bytes += d::bytes_of(r.options);
    if (option_bytes > max_sweep_option_bytes)
      d::fail(where, "the runs hold more than " + std::to_string(max_sweep_option_bytes >> 20) +
                         " MiB of option names and values (after " +
                         std::to_string(runs.size() + 1) +
                         " runs; each run holds its own copy of the common options)");
    if (cost > 0) {
      r.cost = cost;
    } else {
      const io::json* n = r.options.contains("particles") ? &r.options["particles"] : nullptr;
      const double particles = n && n->is_number() ? n->get<double>() : 2000.0;
      r.cost = std::pow(std::max(particles, 1.0), 1.5);
    }
    runs.push_back(std::move(r));
  };

  if (spec.contains("grid")) {
    const auto f = d::grid_factors(spec["grid"], source + ".grid");
    std::size_t total = 1;
    for (const auto& [k, vs] : f) {
      if (total > max_sweep_runs / vs.size())
        d::fail(source + ".grid", "more than " + std::to_string(max_sweep_runs) + " runs");
      total *= vs.size();
    }
    std::vector<std::size_t> at(f.size(), 0);
    for (std::size_t n = 0; n < total; ++n) {
      io::json o = io::json::object();
      for (std::size_t q = 0; q < f.size(); ++q) o[f[q].first] = f[q].second[at[q]];
      add(program, std::move(o), 0, source + ".grid");
      for (std::size_t q = f.size(); q-- > 0;) {  // the last factor varies fastest
        if (++at[q] < f[q].second.size()) break;
        at[q] = 0;
      }
    }
  }
  if (spec.contains("runs")) {
    const io::json& list = spec["runs"];
    if (!list.is_array()) d::fail(source + ".runs", "must be a list of objects");
    for (std::size_t k = 0; k < list.size(); ++k) {
      const std::string where = source + ".runs[" + std::to_string(k) + "]";
      if (!list[k].is_object()) d::fail(where, "must be an object of options");
      std::string prog = program;
      double cost = 0;
      io::json o = io::json::object();
      for (const auto& [key, v] : list[k].items()) {
        if (key == "program") {
          if (!v.is_string()) d::fail(where + ".program", "must be a program name");
          prog = v.get<std::string>();
        } else if (key == "cost") {
          if (!v.is_number() || !(v.get<double>() > 0) || !std::isfinite(v.get<double>()))
            d::fail(where + ".cost", "must be a number in (0, inf)");
          cost = v.get<double>();
        } else {
          d::check_option(key, v, where);
          o[key] = v;
        }
      }
      add(std::move(prog), std::move(o), cost, where);
    }
  }

  if (runs.empty()) d::fail(source, "names no runs (an empty 'runs' list and no 'grid')");

  // Names: the program and the options whose values differ between runs.
  std::vector<std::string> keys, varied;
  for (const sweep_run& r : runs)
    for (const auto& [k, v] : r.options.items())
      if (std::find(keys.begin(), keys.end(), k) == keys.end()) keys.push_back(k);
  for (const std::string& k : keys) {
    const io::json* first = runs.front().options.contains(k) ? &runs.front().options[k] : nullptr;
    for (const sweep_run& r : runs)
      if (!first || !r.options.contains(k) || r.options[k] != *first) {
        varied.push_back(k);
        break;
      }
  }
  std::map<std::string, std::size_t> first_of, same;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    sweep_run& r = runs[k];
    const std::string canonical = r.program + " " + r.options.dump();
    std::string name = r.program;
    for (const std::string& key : varied)
      if (r.options.contains(key)) {
        std::string v = d::flag_value(r.options[key]);
        for (char& c : v)
          if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '+' || c == '-'))
            c = '_';
        ((name += "_") += key) += "-";
        name += v;
      }
    if (name.size() > 96 || first_of.count(name)) {
      char hex[17];
      std::snprintf(hex, sizeof hex, "%016llx",
                    static_cast<unsigned long long>(d::fnv1a(canonical)));
      name = r.program + "_" + hex;
    }
    if (const auto [it, fresh] = same.emplace(canonical, k); !fresh)
      d::fail(source, "runs " + std::to_string(it->second + 1) + " and " + std::to_string(k + 1) +
                          " are the same (" + io::detail::printable(canonical) + ")");
    if (first_of.count(name))
      d::fail(source, "runs " + std::to_string(first_of[name] + 1) + " and " +
                          std::to_string(k + 1) + " get the same name " + name);
    first_of[name] = k;
    r.name = std::move(name);
  }
  return runs;
}

/// @brief The compact form on its own: `program` with common options `options` (a JSON
/// object) and the factors of `grid`.
inline std::vector<sweep_run> parse_sweep_grid(const std::string& program, const io::json& options,
                                               const std::string& grid) {
  io::json spec = io::json::object();
  spec["program"] = program;
  spec["options"] = options;
  spec["grid"] = grid;
  return parse_sweep(spec.dump(), "--grid");
}

}  // namespace rockdem::ensemble
