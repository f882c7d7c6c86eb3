#pragma once
/// @file
/// @brief The work queue of an ensemble on one machine: independent tasks (simulations that do
/// not depend on each other) handed out to a fixed number of worker threads as they free, in a
/// given order (longest_first: the longest expected first, so that a long task does not start
/// last and keep the others waiting). Each task's result is a byte string, so that the same
/// tasks can be spread over MPI ranks instead (ensemble/mpi_work_queue.hpp) with the same
/// results: a task's result depends on its index alone, never on where or when it ran.

#include <algorithm>
#include <condition_variable>
#include <cstddef>
#include <cstring>
#include <exception>
#include <mutex>
#include <numeric>
#include <stdexcept>
#include <string>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>

namespace rockdem::ensemble {

/// @brief The indices 0..n-1 ordered by decreasing expected cost, ties in index order.
inline std::vector<std::size_t> longest_first(const std::vector<double>& cost) {
  std::vector<std::size_t> order(cost.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return cost[a] > cost[b]; });
  return order;
}

/// @brief Check that `order` holds each of 0..n-1 once; throws std::invalid_argument otherwise.
inline void check_order(std::size_t n, const std::vector<std::size_t>& order) {
  std::vector<char> seen(n, 0);
  for (const std::size_t i : order) {
    if (i >= n || seen[i])
      throw std::invalid_argument("ensemble: the task order must hold each of 0.." +
                                  std::to_string(n) + "-1 once (" + std::to_string(i) + ")");
    seen[i] = 1;
  }
  if (order.size() != n)
    throw std::invalid_argument("ensemble: the task order has " + std::to_string(order.size()) +
                                " entries for " + std::to_string(n) + " tasks");
}

/// @brief Run `task(i)` (returning std::string) for every i in `order` on `jobs` threads, taking
/// the next index as a thread frees. `done(i, result)` is called on the calling thread after
/// each task, in the order they finish (progress lines, a merged table written as results
/// come). Returns the results by index. The first exception a task or `done` throws stops the
/// handing out; the tasks already running finish, then it is rethrown.
template <class Task, class Done>
std::vector<std::string> run_local(std::size_t n, const std::vector<std::size_t>& order,
                                   unsigned jobs, Task&& task, Done&& done) {
  check_order(n, order);
  if (jobs < 1) throw std::invalid_argument("ensemble: jobs must be at least 1");
  std::vector<std::string> results(n);
  std::mutex m;
  std::condition_variable cv;
  std::size_t next = 0;               // into order
  std::vector<std::size_t> finished;  // indices whose `done` is still to be called
  std::exception_ptr failure;
  const auto threads =
      static_cast<unsigned>(std::min<std::size_t>(jobs, std::max<std::size_t>(n, 1)));
  unsigned running = threads;
  const auto worker = [&] {
    std::unique_lock lock(m);
    while (!failure && next < order.size()) {
      const std::size_t i = order[next++];
      lock.unlock();
      std::string r;
      std::exception_ptr e;
      try {
        r = task(i);
      } catch (...) {
        e = std::current_exception();
      }
      lock.lock();
      if (e) {
        // Another worker may have failed first (cppcheck sees one thread only).
        // cppcheck-suppress knownConditionTrueFalse
        if (!failure) failure = e;
      } else {
        results[i] = std::move(r);
        finished.push_back(i);
      }
      cv.notify_all();
    }
    --running;
    cv.notify_all();
  };
  std::vector<std::thread> pool;
  for (unsigned k = 0; k < threads; ++k) pool.emplace_back(worker);
  {
    std::unique_lock lock(m);
    while (true) {
      cv.wait(lock, [&] { return !finished.empty() || running == 0; });
      std::vector<std::size_t> batch;
      batch.swap(finished);
      const bool stopped = static_cast<bool>(failure);
      lock.unlock();
      std::exception_ptr e;
      try {
        for (const std::size_t i : batch)
          if (!stopped) done(i, static_cast<const std::string&>(results[i]));
      } catch (...) {
        e = std::current_exception();  // the workers finish their tasks, then it is rethrown
      }
      lock.lock();
      if (e && !failure) failure = e;
      if (running == 0 && finished.empty()) break;
    }
  }
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  return results;
}

/// @brief A trivially copyable task result as the byte string the queues carry, and back.
template <class T>
std::string to_bytes(const T& v) {
  static_assert(std::is_trivially_copyable_v<T>, "ensemble: a result must be trivially copyable");
  std::string bytes(sizeof v, '\0');
  std::memcpy(bytes.data(), &v, sizeof v);
  return bytes;
}
template <class T>
std::vector<T> from_bytes(const std::vector<std::string>& raw) {
  static_assert(std::is_trivially_copyable_v<T>, "ensemble: a result must be trivially copyable");
  std::vector<T> out(raw.size());
  for (std::size_t k = 0; k < raw.size(); ++k) {
    if (raw[k].size() != sizeof(T))
      throw std::runtime_error("ensemble: a result of the wrong size");
    std::memcpy(&out[k], raw[k].data(), sizeof(T));
  }
  return out;
}

/// @brief run_local as a map for callers that take `map(n, cost, task)`
/// (lab::run_macro_tests_averaged): task(k) for k < n on `jobs` threads, the longest first by
/// cost[k], the results by k. A task's result is a trivially copyable value.
struct threaded_map {
  unsigned jobs = 1;

  template <class Task>
  auto operator()(std::size_t n, const std::vector<double>& cost, Task&& task) const {
    using result = std::invoke_result_t<Task&, std::size_t>;
    return from_bytes<result>(run_local(
        n, longest_first(cost), jobs, [&](std::size_t k) { return to_bytes(task(k)); },
        [](std::size_t, const std::string&) {}));
  }
};

}  // namespace rockdem::ensemble
