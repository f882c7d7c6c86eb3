#pragma once
/// @file
/// @brief The work queue of an ensemble spread over MPI ranks (needs <mpi.h>: the CMake target
/// rockdem::mpi). Rank 0 holds the queue: its main thread hands the next task to whichever slot
/// asks (a slot: one of `jobs` worker threads on a rank, rank 0's own included), and each slot
/// sends its result back with its next request. Tasks therefore go out as slots free, in the
/// given order (longest_first), however much their lengths differ, with no other scheduler.
///
/// Only the main thread of a rank calls MPI (MPI_THREAD_FUNNELED is enough). Rank 0's main thread
/// polls for requests with MPI_Iprobe and sleeps 1 ms between empty polls, so that it takes no
/// core from the tasks; a slot on another rank waits for its next index in MPI_Recv for at most
/// that long.
///
/// Every rank gets every result (MPI_Bcast at the end), so that a computation driven by the
/// results (a calibration step) goes on the same on all ranks. A task's result depends on its
/// index alone: the results are those of run_local (ensemble/work_queue.hpp), bit for bit.

#include "rockdem/ensemble/work_queue.hpp"

#include <mpi.h>

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>

namespace rockdem::ensemble {

namespace detail::mpi_queue {

inline constexpr int request_tag = 7301;  // slot -> rank 0: [index][ok][result or message]
inline constexpr int assign_tag = 7302;   // rank 0 -> slot: the next index, or -1: stop

inline void check(int rc, const char* what) {
  if (rc != MPI_SUCCESS) throw std::runtime_error(std::string("MPI: ") + what + " failed");
}

// A finished task: its index (-1: none yet, a slot's first request), whether it succeeded, and
// its result (or the exception's message).
struct outcome {
  std::int64_t index = -1;
  bool ok = true;
  std::string bytes;
};

inline std::string pack(const outcome& o) {
  std::string m(sizeof(std::int64_t) + 1, '\0');
  std::memcpy(m.data(), &o.index, sizeof o.index);
  m[sizeof(std::int64_t)] = o.ok ? 1 : 0;
  return m + o.bytes;
}

inline outcome unpack(const std::string& m) {
  if (m.size() < sizeof(std::int64_t) + 1) throw std::runtime_error("MPI: short request message");
  outcome o;
  std::memcpy(&o.index, m.data(), sizeof o.index);
  o.ok = m[sizeof(std::int64_t)] != 0;
  o.bytes = m.substr(sizeof(std::int64_t) + 1);
  return o;
}

inline void send_request(MPI_Comm comm, const outcome& o) {
  const std::string m = pack(o);
  check(MPI_Send(m.data(), static_cast<int>(m.size()), MPI_BYTE, 0, request_tag, comm), "MPI_Send");
}

inline std::int64_t receive_assignment(MPI_Comm comm) {
  std::int64_t i = -1;
  check(MPI_Recv(&i, 1, MPI_INT64_T, 0, assign_tag, comm, MPI_STATUS_IGNORE), "MPI_Recv");
  return i;
}

template <class Task>
outcome run_task(Task& task, std::size_t i) {
  outcome o;
  o.index = static_cast<std::int64_t>(i);
  try {
    o.bytes = task(i);
  } catch (const std::exception& e) {
    o.ok = false;
    o.bytes = e.what();
  } catch (...) {
    o.ok = false;
    o.bytes = "unknown exception";
  }
  return o;
}

// The slots of a rank other than 0: `jobs` tasks at a time, each on its own thread; the main
// thread sends each result with the next request and starts what rank 0 assigns.
template <class Task>
void serve_remote(MPI_Comm comm, unsigned jobs, Task& task) {
  std::mutex m;
  std::condition_variable cv;
  std::vector<outcome> finished;
  std::vector<std::thread> threads;
  unsigned open = 0;
  const auto start = [&](std::int64_t i) {
    ++open;
    threads.emplace_back([&, i] {
      outcome o = run_task(task, static_cast<std::size_t>(i));
      const std::lock_guard lock(m);
      finished.push_back(std::move(o));
      cv.notify_all();
    });
  };
  for (unsigned k = 0; k < jobs; ++k) {
    send_request(comm, outcome{});
    if (const std::int64_t i = receive_assignment(comm); i >= 0) start(i);
  }
  while (open > 0) {
    std::vector<outcome> batch;
    {
      std::unique_lock lock(m);
      cv.wait(lock, [&] { return !finished.empty(); });
      batch.swap(finished);
    }
    for (const outcome& o : batch) {
      --open;
      send_request(comm, o);
      if (const std::int64_t i = receive_assignment(comm); i >= 0) start(i);
    }
  }
  for (std::thread& t : threads) t.join();
}

// Broadcast rank 0's verdict and results to every rank.
inline std::vector<std::string> broadcast(MPI_Comm comm, int rank, std::vector<std::string> results,
                                          std::string failure, bool failed) {
  std::uint64_t head[2] = {failed ? 1u : 0u, static_cast<std::uint64_t>(results.size())};
  check(MPI_Bcast(head, 2, MPI_UINT64_T, 0, comm), "MPI_Bcast");
  std::vector<std::uint64_t> sizes;
  std::string all;
  if (rank == 0) {
    if (head[0]) {
      sizes.push_back(failure.size());
      all = std::move(failure);
    } else {
      for (const std::string& r : results) sizes.push_back(r.size()), all += r;
    }
  }
  sizes.resize(head[0] ? 1 : head[1]);
  check(MPI_Bcast(sizes.data(), static_cast<int>(sizes.size()), MPI_UINT64_T, 0, comm),
        "MPI_Bcast");
  std::uint64_t total = 0;
  for (const std::uint64_t s : sizes) total += s;
  all.resize(total);
  // In pieces below 2^31 bytes, MPI's count being an int.
  constexpr std::uint64_t piece = std::uint64_t{1} << 30;
  for (std::uint64_t at = 0; at < total; at += piece)
    check(MPI_Bcast(all.data() + at, static_cast<int>(std::min(piece, total - at)), MPI_BYTE, 0,
                    comm),
          "MPI_Bcast");
  if (head[0]) throw std::runtime_error(all);
  results.assign(sizes.size(), std::string());
  std::uint64_t at = 0;
  for (std::size_t k = 0; k < sizes.size(); ++k) {
    results[k] = all.substr(at, sizes[k]);
    at += sizes[k];
  }
  return results;
}

}  // namespace detail::mpi_queue

/// @brief MPI for the lifetime of this object, with MPI_THREAD_FUNNELED (only the main thread
/// calls MPI, as run_mpi needs): MPI_Init_thread on construction, MPI_Finalize on destruction.
struct mpi_session {
  int rank = 0, size = 1;

  /// @throws std::runtime_error when MPI does not start or offers less than FUNNELED (MPI then
  /// finalized again).
  mpi_session(int& argc, char**& argv) {
    int provided = 0;
    if (MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS)
      throw std::runtime_error("MPI_Init_thread failed");
    if (provided < MPI_THREAD_FUNNELED) {
      MPI_Finalize();
      throw std::runtime_error("MPI offers no MPI_THREAD_FUNNELED");
    }
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
  }
  mpi_session(const mpi_session&) = delete;
  mpi_session& operator=(const mpi_session&) = delete;
  ~mpi_session() { MPI_Finalize(); }

  /// @brief End every process of the job: for a failure on one rank that the others cannot
  /// follow (they would wait for it forever).
  [[noreturn]] static void abort(int code) {
    MPI_Abort(MPI_COMM_WORLD, code);
    std::abort();
  }
};

/// @brief Run `task(i)` (returning std::string) for every i in 0..n-1 over the ranks of `comm`,
/// `jobs` at a time on each rank. Collective: every rank calls it with the same n and jobs. On
/// rank 0, `order` (the handing-out order; ignored elsewhere) is checked and `done(i, result)` is
/// called on the main thread after each task, in the order they finish. Returns the results by
/// index on every rank. A task that throws, on any rank, stops the handing out; the running
/// tasks finish, then every rank throws std::runtime_error with the first message.
template <class Task, class Done>
std::vector<std::string> run_mpi(MPI_Comm comm, std::size_t n,
                                 const std::vector<std::size_t>& order, unsigned jobs, Task&& task,
                                 Done&& done) {
  namespace q = detail::mpi_queue;
  if (jobs < 1) throw std::invalid_argument("ensemble: jobs must be at least 1");
  int rank = 0, size = 1;
  q::check(MPI_Comm_rank(comm, &rank), "MPI_Comm_rank");
  q::check(MPI_Comm_size(comm, &size), "MPI_Comm_size");
  // Every rank's slot count, for rank 0 to know how many slots to stop.
  const auto my_jobs = static_cast<std::uint64_t>(jobs);
  std::vector<std::uint64_t> slots(rank == 0 ? static_cast<std::size_t>(size) : 0);
  q::check(MPI_Gather(&my_jobs, 1, MPI_UINT64_T, slots.data(), 1, MPI_UINT64_T, 0, comm),
           "MPI_Gather");
  if (rank != 0) {
    q::serve_remote(comm, jobs, task);
    return q::broadcast(comm, rank, {}, {}, false);
  }

  // Rank 0: a check of `order` that fails must still let the others finish: they are told to
  // stop at their first request.
  std::string failure;
  bool failed = false;
  try {
    check_order(n, order);
  } catch (const std::exception& e) {
    failed = true;
    failure = e.what();
  }
  std::uint64_t remote_slots = 0;
  for (int r = 1; r < size; ++r) remote_slots += slots[static_cast<std::size_t>(r)];

  std::vector<std::string> results(n);
  std::size_t received = 0;
  std::mutex m;
  std::condition_variable cv;
  std::size_t next = 0;
  std::vector<q::outcome> local_finished;
  unsigned local_running = 0;
  const auto take = [&]() -> std::optional<std::size_t> {  // called with m held
    if (failed || next >= order.size()) return std::nullopt;
    return order[next++];
  };
  const auto record = [&](q::outcome&& o) {  // main thread, m not held
    const auto i = static_cast<std::size_t>(o.index);
    if (!o.ok) {
      const std::lock_guard lock(m);
      if (!failed) failed = true, failure = std::move(o.bytes);
      return;
    }
    results[i] = std::move(o.bytes);
    ++received;
    bool stop = false;
    {
      const std::lock_guard lock(m);
      stop = failed;
    }
    if (stop) return;
    try {
      done(i, static_cast<const std::string&>(results[i]));
    } catch (const std::exception& e) {
      const std::lock_guard lock(m);
      // A task may have failed meanwhile (cppcheck sees one thread only).
      // cppcheck-suppress knownConditionTrueFalse
      if (!failed) failed = true, failure = e.what();
    }
  };

  std::vector<std::thread> pool;
  local_running = jobs;
  for (unsigned k = 0; k < jobs; ++k)
    pool.emplace_back([&] {
      std::unique_lock lock(m);
      while (const auto i = take()) {
        lock.unlock();
        q::outcome o = q::run_task(task, *i);
        lock.lock();
        local_finished.push_back(std::move(o));
        cv.notify_all();
      }
      --local_running;
      cv.notify_all();
    });

  std::uint64_t stopped = 0;
  while (true) {
    std::vector<q::outcome> batch;
    bool local_done = false;
    {
      std::unique_lock lock(m);
      if (local_finished.empty() && local_running > 0)
        cv.wait_for(lock, std::chrono::milliseconds(1));
      batch.swap(local_finished);
      local_done = local_running == 0;
    }
    for (q::outcome& o : batch) record(std::move(o));
    int flag = 0;
    MPI_Status st;
    q::check(MPI_Iprobe(MPI_ANY_SOURCE, q::request_tag, comm, &flag, &st), "MPI_Iprobe");
    if (flag) {
      int count = 0;
      q::check(MPI_Get_count(&st, MPI_BYTE, &count), "MPI_Get_count");
      std::string msg(static_cast<std::size_t>(count), '\0');
      q::check(MPI_Recv(msg.data(), count, MPI_BYTE, st.MPI_SOURCE, q::request_tag, comm,
                        MPI_STATUS_IGNORE),
               "MPI_Recv");
      q::outcome o = q::unpack(msg);
      if (o.index >= 0) record(std::move(o));
      std::int64_t assign = -1;
      {
        const std::lock_guard lock(m);
        if (const auto i = take()) assign = static_cast<std::int64_t>(*i);
      }
      if (assign < 0) ++stopped;
      q::check(MPI_Send(&assign, 1, MPI_INT64_T, st.MPI_SOURCE, q::assign_tag, comm), "MPI_Send");
    }
    if (local_done && stopped == remote_slots) break;
    if (!flag && batch.empty() && local_done)
      std::this_thread::sleep_for(std::chrono::milliseconds(1));  // only remote slots left
  }
  for (std::thread& t : pool) t.join();
  if (!failed && received != n) failed = true, failure = "ensemble: a task gave no result";
  return q::broadcast(comm, rank, std::move(results), std::move(failure), failed);
}

/// @brief run_mpi as a map for callers that take `map(n, cost, task)`, as threaded_map: task(k)
/// for k < n over the ranks of `comm`, `jobs` on each, the longest first; every rank gets the
/// results by k.
struct mpi_map {
  MPI_Comm comm = MPI_COMM_WORLD;
  unsigned jobs = 1;

  template <class Task>
  auto operator()(std::size_t n, const std::vector<double>& cost, Task&& task) const {
    using result = std::invoke_result_t<Task&, std::size_t>;
    return from_bytes<result>(run_mpi(
        comm, n, longest_first(cost), jobs, [&](std::size_t k) { return to_bytes(task(k)); },
        [](std::size_t, const std::string&) {}));
  }
};

}  // namespace rockdem::ensemble
