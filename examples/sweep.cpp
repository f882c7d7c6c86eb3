// sweep: an ensemble of runs (seed studies, parameter sweeps) of the laboratory programs,
// spread over MPI ranks (mpirun, srun), over local processes (--jobs N), or one run at a time
// (--index I, for a Slurm job array or GNU parallel). A run is one program of examples/ with its
// options; it runs as a child process and writes its own directory, so that the same options
// give the same files wherever it ran.
//
// Input: a sweep file (--file, JSON; ensemble/sweep_plan.hpp) or the compact cartesian form
// (--program paper_ucs --grid "seed 1-10 x control {axial, radial}" --options
// '{"particles": 500}'). Every run is checked (its program's --check) before any starts.
// Outputs go to --out DIR:
//   runs/NAME/       the run's own outputs (summary.json, curve.csv, ...), moved there whole
//                    when the run has succeeded
//   runs/NAME.json   the run's record: program, options, status, message, results, timing
//   failed/NAME/     the outputs of a run that failed; logs/NAME.log its stdout and stderr
//   summary.csv, summary.json   every run's options beside its results, in the sweep's order
//   timing.csv       each run's wall time, rank and host; sweep.json the list of runs
// Starting the same sweep again skips the runs already complete (a killed sweep resumes) and
// retries those that failed.

#include <rockdem/ensemble/child_process.hpp>
#include <rockdem/ensemble/launcher.hpp>
#include <rockdem/ensemble/sweep_plan.hpp>
#include <rockdem/ensemble/work_queue.hpp>
#include <rockdem/io/atomic_file.hpp>
#include <rockdem/io/csv.hpp>
#include <rockdem/io/json.hpp>
#include <rockdem/io/options.hpp>
#include <rockdem/io/program.hpp>

#if ROCKDEM_HAVE_MPI
#include <rockdem/ensemble/mpi_work_queue.hpp>
#endif

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace {

using namespace rockdem;
namespace fs = std::filesystem;

struct parameters {
  std::string file, program, grid, options, programs, out = "out/sweep";
  std::int64_t jobs = 1, index = -1, list = 0, retry_failed = 1;
};

io::options make_options(parameters& p) {
  io::options o("sweep",
                "Run an ensemble of paper_ucs, paper_brazilian, paper_tension or calibrate runs "
                "over MPI ranks, local processes or one entry at a time; merge their summaries.");
  o.text("file", p.file, "sweep file (JSON: program, options, grid, runs)")
      .text("program", p.program, "with --grid: the program of every run")
      .text("grid", p.grid,
            "the runs as a cartesian product, e.g. \"seed 1-10 x control {axial, radial}\"")
      .text("options", p.options,
            "with --grid: options of every run, a JSON object such as '{\"particles\": 500}'")
      .text("out", p.out, "output directory of the sweep")
      .integer("jobs", p.jobs, 1, 1024, "runs at a time on this machine (under MPI: on each rank)")
      .integer("index", p.index, -1, 99'999,
               "run only the run with this 0-based index (-1: all), e.g. $SLURM_ARRAY_TASK_ID")
      .integer("list", p.list, 0, 1, "1: print the runs (index, name, cost, flags) and exit")
      .integer("retry_failed", p.retry_failed, 0, 1,
               "1: a restarted sweep runs the runs that failed again; 0: it keeps their records")
      .text("programs", p.programs,
            "directory holding the programs (default: the directory of this program)");
  return o;
}

// --- the environment: MPI or not -------------------------------------------------------------

struct environment {
  int rank = 0, size = 1;
  bool mpi = false;
  bool root() const { return rank == 0; }
};

std::string host_name() {
  char h[256] = {};
  if (::gethostname(h, sizeof h - 1) != 0) return "unknown";
  return h;
}

fs::path own_directory() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::current_path() : self.parent_path();
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// --- one run ---------------------------------------------------------------------------------

const char* results_file(const std::string& program) {
  return program == "calibrate" ? "calibration.json" : "summary.json";
}

// The last non-empty line of a log, the tail of a long one only.
std::string last_line(const fs::path& log) {
  std::string text;
  try {
    const auto size = fs::file_size(log);
    text = io::read_file(log, std::max<std::uintmax_t>(size, 1));
  } catch (const std::exception&) {
    return "";
  }
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r' || text.back() == ' '))
    text.pop_back();
  const auto nl = text.find_last_of("\r\n");
  return nl == std::string::npos ? text : text.substr(nl + 1);
}

void replace_all(std::string& s, const std::string& from, const std::string& to) {
  if (from.empty()) return;
  for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
    s.replace(at, from.size(), to);
}

struct sweep_context {
  std::vector<ensemble::sweep_run> runs;
  fs::path out, programs;
  environment env;
  std::string host = host_name();
};

// Run `r` (number `index`) as a child process; returns its record (JSON text), also written as
// runs/NAME.json. The run writes into runs/.tmp-NAME-PID, moved to runs/NAME (or failed/NAME)
// once it has ended: a run directory is always a finished run.
std::string execute(const sweep_context& c, std::size_t index) {
  const ensemble::sweep_run& r = c.runs[index];
  const fs::path tmp = c.out / "runs" / (".tmp-" + r.name + "-" + std::to_string(::getpid()));
  const fs::path log = c.out / "logs" / (r.name + ".log");
  const fs::path done_dir = c.out / "runs" / r.name, failed_dir = c.out / "failed" / r.name;
  std::error_code ec;
  fs::remove_all(tmp, ec);
  fs::remove(log, ec);
  std::vector<std::string> args = ensemble::run_flags(r);
  args.push_back("--out");
  args.push_back(tmp.string());
  const auto t0 = std::chrono::steady_clock::now();
  const ensemble::child_status st = ensemble::run_child(c.programs / r.program, args, log);
  const double wall = seconds_since(t0);

  const fs::path dest = st.ok() ? done_dir : failed_dir;
  fs::remove_all(done_dir, ec);
  fs::remove_all(failed_dir, ec);
  if (fs::exists(tmp)) {
    fs::rename(tmp, dest, ec);
    if (ec)
      throw io_error("cannot move " + tmp.string() + " to " + dest.string() + ": " + ec.message());
  }

  io::json rec = io::json::object();
  rec["index"] = index;
  rec["name"] = r.name;
  rec["program"] = r.program;
  rec["options"] = r.options;
  rec["status"] = st.ok() ? "ok" : "failed";
  rec["exit"] = st.describe();
  std::string message;
  if (!st.ok()) {
    message = last_line(log);
    replace_all(message, tmp.string(), dest.string());
  }
  rec["message"] = message;
  io::json results = io::json::object();
  if (const fs::path f = dest / results_file(r.program); fs::exists(f)) {
    try {
      results = io::json::parse(io::read_file(f, std::max<std::uintmax_t>(fs::file_size(f), 1)));
    } catch (const std::exception& e) {
      rec["status"] = "failed";
      rec["message"] = std::string("cannot read ") + results_file(r.program) + ": " + e.what();
    }
  } else if (st.ok()) {
    rec["status"] = "failed";
    rec["message"] = std::string("no ") + results_file(r.program) + " written";
  }
  rec["results"] = std::move(results);
  io::json timing = io::json::object();
  timing["wall_time_s"] = wall;
  timing["rank"] = c.env.rank;
  timing["host"] = c.host;
  rec["timing"] = std::move(timing);
  const std::string text = io::json_text(rec);
  io::write_file_atomically(c.out / "runs" / (r.name + ".json"), text + "\n");
  return text;
}

// The record of an earlier start of this sweep, if it holds this run's program and options.
std::optional<io::json> earlier_record(const sweep_context& c, std::size_t index) {
  const ensemble::sweep_run& r = c.runs[index];
  const fs::path f = c.out / "runs" / (r.name + ".json");
  std::error_code ec;
  if (!fs::exists(f, ec)) return std::nullopt;
  try {
    io::json rec = io::json::parse(io::read_file(f, std::max<std::uintmax_t>(fs::file_size(f), 1)));
    if (rec.value("program", "") != r.program || rec["options"] != r.options) return std::nullopt;
    const bool ok = rec.value("status", "") == "ok";
    if (ok && !fs::is_directory(c.out / "runs" / r.name)) return std::nullopt;
    rec["index"] = index;
    return rec;
  } catch (const std::exception&) {
    return std::nullopt;  // a damaged record: the run is done again
  }
}

// --- the merged tables ---------------------------------------------------------------------------

// Scalars of a summary, nested objects one level deep as "outer.inner"; the run's parameters
// and settings (already in the options columns) and lists are left out.
void flatten(const io::json& j, const std::string& prefix,
             std::vector<std::pair<std::string, io::json>>& out, int depth = 0) {
  for (const auto& [k, v] : j.items()) {
    if (depth == 0 && (k == "parameters" || k == "settings")) continue;
    if (v.is_object()) {
      if (depth == 0) flatten(v, prefix + k + ".", out, 1);
    } else if (!v.is_array()) {
      out.emplace_back(prefix + k, v);
    }
  }
}

std::string cell(const io::json& v) {
  if (v.is_null()) return "";
  if (v.is_string()) return v.get<std::string>();
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number_integer()) return v.dump();
  return io::format_number(v.get<double>());
}

// A CSV field, quoted where it must be (RFC 4180).
std::string field(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string q = "\"";
  for (const char ch : s) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return q + "\"";
}

// summary.csv, summary.json and timing.csv from the records so far (null: not run yet).
void write_tables(const sweep_context& c, const std::vector<std::optional<io::json>>& records) {
  std::vector<std::string> option_keys, result_keys;
  const auto add_key = [](std::vector<std::string>& keys, const std::string& k) {
    if (std::find(keys.begin(), keys.end(), k) == keys.end()) keys.push_back(k);
  };
  std::vector<std::vector<std::pair<std::string, io::json>>> flat(records.size());
  for (const auto& r : c.runs)
    for (const auto& [k, v] : r.options.items()) add_key(option_keys, k);
  for (std::size_t i = 0; i < records.size(); ++i)
    if (records[i]) {
      flatten((*records[i])["results"], "", flat[i]);
      for (const auto& [k, v] : flat[i]) add_key(result_keys, k);
    }
  // A result named like an option (particles: asked for, and the count packed) gets "result.".
  std::vector<std::string> result_columns;
  for (const std::string& k : result_keys)
    result_columns.push_back(
        std::find(option_keys.begin(), option_keys.end(), k) != option_keys.end() ? "result." + k
                                                                                  : k);

  std::string csv = "index,name,program,status,exit,message";
  for (const std::string& k : option_keys) (csv += ',') += field(k);
  for (const std::string& k : result_columns) (csv += ',') += field(k);
  csv += '\n';
  std::string timing = "index,name,status,wall_time_s,rank,host\n";
  io::json all = io::json::array();
  for (std::size_t i = 0; i < c.runs.size(); ++i) {
    const ensemble::sweep_run& r = c.runs[i];
    const io::json* rec = records[i] ? &*records[i] : nullptr;
    const std::string status = rec ? rec->value("status", "") : "pending";
    csv += std::to_string(i) + "," + field(r.name) + "," + r.program + "," + status + "," +
           field(rec ? rec->value("exit", "") : "") + "," +
           field(rec ? rec->value("message", "") : "");
    for (const std::string& k : option_keys) {
      csv += ',';
      csv += field(r.options.contains(k) ? cell(r.options[k]) : "");
    }
    std::map<std::string, std::string> values;
    for (const auto& [fk, fv] : flat[i]) values[fk] = cell(fv);
    for (const std::string& k : result_keys) {
      csv += ',';
      if (const auto it = values.find(k); it != values.end()) csv += field(it->second);
    }
    csv += '\n';
    io::json row = io::json::object();
    row["index"] = i;
    row["name"] = r.name;
    row["program"] = r.program;
    row["status"] = status;
    row["exit"] = rec ? (*rec)["exit"] : io::json("");
    row["message"] = rec ? (*rec)["message"] : io::json("");
    row["options"] = r.options;
    row["results"] = rec ? (*rec)["results"] : io::json::object();
    all.push_back(std::move(row));
    if (rec && rec->contains("timing")) {
      const io::json& t = (*rec)["timing"];
      timing += std::to_string(i) + "," + field(r.name) + "," + status + "," +
                cell(t.value("wall_time_s", io::json())) + "," + cell(t.value("rank", io::json())) +
                "," + field(t.value("host", "")) + "\n";
    }
  }
  io::json j = io::json::object();
  j["runs"] = std::move(all);
  io::write_file_atomically(c.out / "summary.csv", csv);
  io::write_json_file(c.out / "summary.json", j);
  io::write_file_atomically(c.out / "timing.csv", timing);
}

// --- checking the runs before any starts ---------------------------------------------------------

// Each run's options through its program's --check (names, types and ranges), `jobs` at a time;
// the first run refused ends the sweep before it starts, with the program's message.
void check_runs(const sweep_context& c, unsigned jobs, std::int64_t only) {
  for (const std::string_view prog : ensemble::sweep_programs) {
    bool used = false;
    for (const auto& r : c.runs) used = used || r.program == prog;
    const fs::path exe = c.programs / std::string(prog);
    if (used && ::access(exe.c_str(), X_OK) != 0)
      throw parameter_error("--programs: no executable " + exe.string() +
                            " (build the examples, or give --programs DIR)");
  }
  const fs::path dir =
      fs::temp_directory_path() / ("rockdem-sweep-check-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  // All the runs, or with --index only its run.
  std::vector<std::size_t> which;
  for (std::size_t i = 0; i < c.runs.size(); ++i)
    if (only < 0 || i == static_cast<std::size_t>(only)) which.push_back(i);
  std::vector<std::size_t> order(which.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::vector<std::string> verdicts;
  try {
    verdicts = ensemble::run_local(
        which.size(), order, jobs,
        [&](std::size_t k) -> std::string {
          const std::size_t i = which[k];
          std::vector<std::string> args = ensemble::run_flags(c.runs[i]);
          args.emplace_back("--check");
          const fs::path log = dir / (std::to_string(i) + ".log");
          const ensemble::child_status st =
              ensemble::run_child(c.programs / c.runs[i].program, args, log);
          std::string why = st.ok() ? "" : last_line(log);
          std::error_code ec;
          fs::remove(log, ec);
          return st.ok() ? std::string() : (why.empty() ? st.describe() : why);
        },
        [](std::size_t, const std::string&) {});
  } catch (...) {
    std::error_code ec;
    fs::remove_all(dir, ec);
    throw;
  }
  std::error_code ec;
  fs::remove_all(dir, ec);
  for (std::size_t k = 0; k < verdicts.size(); ++k)
    if (!verdicts[k].empty())
      throw parameter_error("run " + std::to_string(which[k]) + " (" + c.runs[which[k]].name +
                            "): " + verdicts[k]);
}

// --- the sweep
// ---------------------------------------------------------------------------------------

std::vector<ensemble::sweep_run> read_plan(const parameters& p, const std::string& file_text) {
  if (!p.file.empty()) {
    if (!p.grid.empty() || !p.program.empty() || !p.options.empty())
      throw parameter_error("--file cannot be given with --grid, --program or --options");
    return ensemble::parse_sweep(file_text, p.file);
  }
  if (p.grid.empty()) throw parameter_error("give --file FILE, or --program and --grid");
  if (p.program.empty()) throw parameter_error("--grid needs --program");
  io::json common = io::json::object();
  if (!p.options.empty()) {
    try {
      common = io::json::parse(p.options);
    } catch (const io::json::exception& e) {
      throw parameter_error("--options: not valid JSON (" + io::detail::printable(e.what()) + ")");
    }
    if (!common.is_object()) throw parameter_error("--options: must be a JSON object");
  }
  return ensemble::parse_sweep_grid(p.program, common, p.grid);
}

template <class Distribute>
int run_sweep(const parameters& p, sweep_context& c, Distribute&& distribute) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::size_t n = c.runs.size();
  std::vector<std::optional<io::json>> records(n);
  std::vector<std::size_t> pending;
  std::size_t already = 0;
  if (c.env.root()) {
    for (const char* d : {"runs", "logs", "failed"}) fs::create_directories(c.out / d);
    io::json list = io::json::array();
    for (std::size_t i = 0; i < n; ++i) {
      io::json e = io::json::object();
      e["index"] = i;
      e["name"] = c.runs[i].name;
      e["program"] = c.runs[i].program;
      e["cost"] = c.runs[i].cost;
      e["options"] = c.runs[i].options;
      list.push_back(std::move(e));
    }
    io::write_json_file(c.out / "sweep.json", list);
    for (std::size_t i = 0; i < n; ++i) {
      if (p.index >= 0 && i != static_cast<std::size_t>(p.index)) {
        records[i] = earlier_record(c, i);
        continue;
      }
      std::optional<io::json> rec = earlier_record(c, i);
      const bool keep = rec && ((*rec)["status"] == "ok" || !p.retry_failed);
      if (keep) {
        records[i] = std::move(rec);
        ++already;
      } else {
        pending.push_back(i);
      }
    }
    // The directories that a killed start of these runs left unfinished (only these runs': a
    // job array's other tasks may be running beside this one).
    for (const auto& e : fs::directory_iterator(c.out / "runs")) {
      const std::string f = e.path().filename().string();
      for (const std::size_t i : pending)
        if (f.starts_with(".tmp-" + c.runs[i].name + "-")) fs::remove_all(e.path());
    }
    write_tables(c, records);
  }
  std::vector<double> cost;
  for (const std::size_t i : pending) cost.push_back(c.runs[i].cost);
  const std::vector<std::size_t> order = ensemble::longest_first(cost);

  double total_cost = 0, done_cost = 0;
  for (const double x : cost) total_cost += x;
  std::size_t recorded = 0, failed = 0;  // runs with a record (this start's or an earlier one's)
  for (const auto& r : records) {
    recorded += r.has_value();
    if (r && (*r)["status"] != "ok") ++failed;
  }
  if (c.env.root() && already > 0)
    std::fprintf(stderr, "sweep: %zu of %zu runs already complete, %zu to run\n", already, n,
                 pending.size());
  const auto finished = [&](std::size_t k, const std::string& text) {
    const std::size_t i = pending[k];
    records[i] = io::json::parse(text);
    ++recorded;
    done_cost += cost[k];
    if ((*records[i])["status"] != "ok") {
      ++failed;
      std::fprintf(stderr, "sweep: run %zu (%s) failed: %s: %s\n", i, c.runs[i].name.c_str(),
                   (*records[i])["exit"].get<std::string>().c_str(),
                   (*records[i])["message"].get<std::string>().c_str());
    }
    write_tables(c, records);
    const double elapsed = seconds_since(t0);
    const double left = done_cost > 0 ? elapsed * (total_cost - done_cost) / done_cost : 0;
    std::fprintf(stderr, "sweep: %zu/%zu done, %zu failed, elapsed %.1f s, left ~%.0f s\n",
                 recorded, n, failed, elapsed, left);
  };
  distribute(pending, order, finished);
  if (!c.env.root()) return 0;
  write_tables(c, records);
  std::size_t missing = 0;
  for (const auto& r : records) missing += !r;
  std::fprintf(stderr,
               "sweep: wrote %s/{summary.csv,summary.json,timing.csv}: %zu runs, %zu failed%s\n",
               c.out.string().c_str(), n - missing, failed,
               missing ? (", " + std::to_string(missing) + " not run").c_str() : "");
  return failed > 0 ? 3 : 0;
}

#if ROCKDEM_HAVE_MPI
void broadcast(std::string& s, int rank) {
  std::uint64_t n = s.size();
  MPI_Bcast(&n, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD);
  if (rank != 0) s.assign(n, '\0');
  if (n > 0) MPI_Bcast(s.data(), static_cast<int>(n), MPI_CHAR, 0, MPI_COMM_WORLD);
}
void broadcast(std::vector<std::size_t>& v, int rank) {
  std::vector<std::uint64_t> u(v.begin(), v.end());
  std::uint64_t n = u.size();
  MPI_Bcast(&n, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD);
  u.resize(n);
  if (n > 0) MPI_Bcast(u.data(), static_cast<int>(n), MPI_UINT64_T, 0, MPI_COMM_WORLD);
  if (rank != 0) v.assign(u.begin(), u.end());
}
#endif

// Everything that bad input can stop, done before any run starts: the options, the plan, the
// checks of every run. Returns the exit code when the sweep ends here (--help, --list), or -1.
int prepare(parameters& p, sweep_context& c, std::string& text, int argc, char** argv) {
  io::options o = make_options(p);
  if (!o.parse(argc, argv, std::cout)) return 0;
  io::check_output_directory(p.out);  // a bad --out first, but nothing made before the checks
  if (c.env.mpi && p.index >= 0)
    throw parameter_error(
        "--index runs one entry without MPI (a job array); under mpirun every "
        "rank takes runs from one queue");
  if (!p.file.empty()) {
    try {
      text = io::read_file(p.file, std::size_t{64} << 20);
    } catch (const std::exception& e) {
      throw parameter_error(std::string("--file: ") + e.what());
    }
  }
  c.runs = read_plan(p, text);
  if (p.index >= static_cast<std::int64_t>(c.runs.size()))
    throw parameter_error("--index " + std::to_string(p.index) +
                          " is outside the allowed range [-1, " +
                          std::to_string(c.runs.size() - 1) + "] (the sweep has " +
                          std::to_string(c.runs.size()) + " runs)");
  c.programs = p.programs.empty() ? own_directory() : fs::path(p.programs);
  if (p.list) {
    for (std::size_t i = 0; i < c.runs.size(); ++i) {
      std::string flags;
      for (const std::string& f : ensemble::run_flags(c.runs[i])) flags += " " + f;
      std::printf("%zu %s %s%s\n", i, c.runs[i].name.c_str(), c.runs[i].program.c_str(),
                  flags.c_str());
    }
    return 0;
  }
  check_runs(c, static_cast<unsigned>(p.jobs), p.index);
  c.out = io::make_output_directory(p.out);
  return -1;
}

int main_body(parameters& p, environment& env, int argc, char** argv) {
  sweep_context c;
  c.env = env;
  std::string text;
#if ROCKDEM_HAVE_MPI
  if (env.mpi) {
    // Rank 0 prepares; the others learn whether to go on, and the sweep file's text.
    int code = -1;
    std::exception_ptr error;
    if (env.root()) {
      try {
        code = prepare(p, c, text, argc, argv);
      } catch (const parameter_error&) {
        error = std::current_exception();
        code = 2;
      } catch (...) {
        error = std::current_exception();
        code = 1;
      }
    }
    MPI_Bcast(&code, 1, MPI_INT, 0, MPI_COMM_WORLD);
    if (error) std::rethrow_exception(error);
    if (code >= 0) return code;
    broadcast(text, env.rank);
    if (!env.root()) {
      io::options o = make_options(p);
      std::ostringstream ignored;
      o.parse(argc, argv, ignored);
      c.runs = read_plan(p, text);
      c.programs = p.programs.empty() ? own_directory() : fs::path(p.programs);
      c.out = p.out;
    }
    return run_sweep(p, c,
                     [&](std::vector<std::size_t>& pending, const std::vector<std::size_t>& order,
                         auto& finished) {
                       broadcast(pending, env.rank);
                       ensemble::run_mpi(
                           MPI_COMM_WORLD, pending.size(), order, static_cast<unsigned>(p.jobs),
                           [&](std::size_t k) { return execute(c, pending[k]); }, finished);
                     });
  }
#endif
  if (const int n = ensemble::launched_processes(); ensemble::launched_by_mpi() && n > 1) {
    throw parameter_error("this sweep was built without MPI, but runs as one of " +
                          std::to_string(n) +
                          " MPI processes (each would run every run): install Open MPI "
                          "(libopenmpi-dev openmpi-bin) and build again, or use --jobs");
  }
  if (const int code = prepare(p, c, text, argc, argv); code >= 0) return code;
  return run_sweep(p, c,
                   [&](std::vector<std::size_t>& pending, const std::vector<std::size_t>& order,
                       auto& finished) {
                     ensemble::run_local(
                         pending.size(), order, static_cast<unsigned>(p.jobs),
                         [&](std::size_t k) { return execute(c, pending[k]); }, finished);
                   });
}

}  // namespace

int main(int argc, char** argv) {
  parameters p;
  environment env;
#if ROCKDEM_HAVE_MPI
  std::optional<ensemble::mpi_session> mpi;
  if (ensemble::launched_by_mpi()) {
    try {
      mpi.emplace(argc, argv);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "sweep: error: %s\n", e.what());
      return 1;
    }
    env.mpi = true;
    env.rank = mpi->rank;
    env.size = mpi->size;
  }
#endif
  const int code =
      rockdem::io::guarded_main("sweep", [&] { return main_body(p, env, argc, argv); });
  // A rank that failed where the others cannot follow (an I/O error during the sweep) ends the
  // job; the finished runs are on disk, and the sweep started again resumes.
#if ROCKDEM_HAVE_MPI
  if (mpi && code == 1) ensemble::mpi_session::abort(1);
#endif
  return code;
}
