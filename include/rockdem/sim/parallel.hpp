#pragma once
/// @file
/// @brief Threads for the step, and the chunk plan that makes a run independent of their number.
///
/// The particles are cut into chunks of consecutive indices; the size of a chunk depends on the
/// particle count and the bond list the scene was built with (choose_chunk_size), never on the
/// thread count. A bond or contact (a, b), a < b, belongs to the chunk of a. Its loads go
/// to a and b; b lies at most `reach` chunks after a's (a particle's bonded and touching
/// neighbours have nearby indices in a packing built row by row). The chunks are coloured
/// c mod `colors` with colors = reach + 1: chunks of one colour write disjoint particle ranges,
/// so they run in parallel without locks, and every particle receives its terms in one fixed
/// order (colour by colour, each chunk in list order) whatever the thread count. Pairs that reach
/// farther are deferred to a serial pass after the colours. Results are therefore bit-identical
/// with 1, 2 or 16 threads.

#include "rockdem/core/types.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <memory>
#include <thread>
#include <vector>

namespace rockdem::parallel {

/// @brief How the particles are cut: chunks of `size` particles, `count` of them, coloured
/// c mod `colors`.
struct chunk_plan {
  static constexpr std::size_t colors = 4;  ///< a pair may reach 3 chunks ahead in its colour
  std::size_t size = 1;
  std::size_t count = 0;
  std::size_t n = 0;

  std::size_t begin(std::size_t c) const { return std::min(n, c * size); }
  std::size_t end(std::size_t c) const { return std::min(n, (c + 1) * size); }
  /// @brief The first particle a pair of chunk c may no longer touch in c's colour.
  std::size_t limit(std::size_t c) const { return std::min(n, (c + colors) * size); }
};

/// @brief The chunk size of the fallback rule: at least 256 particles and at most 64 chunks.
inline std::size_t default_chunk_size(std::size_t n) {
  return std::max<std::size_t>(256, (n + 63) / 64);
}

/// @brief The plan for n particles in chunks of `size` (0: default_chunk_size). At most 256
/// chunks (64 per colour) are allowed; a smaller size is raised to that.
inline chunk_plan plan_chunks(std::size_t n, std::size_t size = 0) {
  chunk_plan p;
  p.n = n;
  p.size = std::max<std::size_t>(
      {size > 0 ? size : default_chunk_size(n), (n + 255) / 256, std::size_t{1}});
  p.count = (n + p.size - 1) / p.size;
  return p;
}

/// @brief A chunk size for the pairs (a, b), a < b, of a scene: the smallest of a geometric
/// ladder from max(64, min(min_chunk_size, n / 16), n / 256) up to default_chunk_size(n) for
/// which at most one pair in 500 reaches past its chunk's colour (those run serially after the
/// colours). A deterministic function of the pair list, so that results stay independent of the
/// thread count.
///
/// Each chunk costs a few hundred cycles a step whatever its size (its last bonds, short of a
/// SIMD group, run one at a time; its calls; its partial blocks of contact gaps), so chunks are
/// not made smaller than min_chunk_size: on the peers' 9,501-disk job, one thread, 64 disks a
/// chunk (149 chunks) took 1.189-1.193 s, 128 took 1.151-1.157 s, 256 (38 chunks) 1.113-1.140
/// s; two threads 0.573-0.583, 0.559-0.565 and 0.552-0.561 s. More chunks would only even out
/// the threads' shares of a colour in the phased schedule; the one-pass schedule (sim/schedule.hpp)
/// splits the chunks into runs and needs 4 a thread: a smaller scene still gets 16 chunks where
/// chunks of 64 allow it (4 threads).
inline constexpr std::size_t min_chunk_size = 256;

template <class Pairs, class Ends>
std::size_t choose_chunk_size(std::size_t n, const Pairs& pairs, Ends&& ends) {
  const std::size_t fallback = default_chunk_size(n);
  if (n == 0 || pairs.empty()) return fallback;
  std::size_t size =
      std::max<std::size_t>({64, std::min<std::size_t>(min_chunk_size, n / 16), (n + 255) / 256});
  for (; size < fallback; size += std::max<std::size_t>(1, size / 4)) {
    std::size_t far = 0;
    for (const auto& q : pairs) {
      const auto [a, b] = ends(q);
      const std::size_t c = a / size;
      if (b >= std::min(n, (c + chunk_plan::colors) * size)) ++far;
    }
    if (far * 500 <= pairs.size()) return size;
  }
  return fallback;
}

namespace detail {

/// @brief A spin-wait hint to the processor (x86 pause; nothing elsewhere).
inline void cpu_pause() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

}  // namespace detail

/// @brief A fixed team of threads: `run(job)` calls job(t) for t in [0, size()), t = 0 on the
/// calling thread, and returns when all have finished. An exception thrown by a job is rethrown
/// by `run` (the one of the lowest t). Idle threads spin for spin_time, then sleep on a futex.
class thread_pool {
public:
  explicit thread_pool(unsigned threads) : n_(std::max(1u, threads)), errors_(n_) {
    workers_.reserve(n_ - 1);
    for (unsigned t = 1; t < n_; ++t) workers_.emplace_back([this, t] { work(t); });
  }
  thread_pool(const thread_pool&) = delete;
  thread_pool& operator=(const thread_pool&) = delete;
  ~thread_pool() {
    stop_.store(true, std::memory_order_relaxed);
    generation_.fetch_add(1, std::memory_order_release);
    generation_.notify_all();
    for (auto& w : workers_) w.join();
  }

  unsigned size() const { return n_; }

  template <class Job>
  void run(Job& job) {
    if (n_ == 1) {
      job(0u);
      return;
    }
    call_ = [](void* j, unsigned t) { (*static_cast<Job*>(j))(t); };
    job_ = &job;
    busy_.store(n_ - 1, std::memory_order_relaxed);
    generation_.fetch_add(1, std::memory_order_release);
    generation_.notify_all();
    guarded(0);
    if (!spin([this] { return busy_.load(std::memory_order_acquire) == 0; }))
      for (unsigned b; (b = busy_.load(std::memory_order_acquire)) != 0;)
        busy_.wait(b, std::memory_order_acquire);
    for (const auto& e : errors_)
      if (e) {
        std::exception_ptr first = e;
        for (auto& x : errors_) x = nullptr;
        std::rethrow_exception(first);
      }
  }

private:
  // How long an idle thread spins before it sleeps on a futex: longer than the serial work
  // between two phases of a step (the platen pass: about 15 us on the paper's specimen), so that
  // the threads do not sleep within a step, short enough not to hold a core long from other jobs.
  // Measured by the clock: a pause instruction lasts from about 3 to 40 ns depending on the
  // processor (24.5 ns on the Zen 5 here), so a count of them is no measure of time.
  static constexpr std::chrono::microseconds spin_time{200};

  /// @brief Spin until ready() or spin_time has passed; returns ready().
  template <class Ready>
  static bool spin(Ready&& ready) {
    const auto t0 = std::chrono::steady_clock::now();
    for (;;) {
      for (int k = 0; k < 64; ++k) {
        if (ready()) return true;
        detail::cpu_pause();
      }
      if (std::chrono::steady_clock::now() - t0 > spin_time) return ready();
    }
  }

  void guarded(unsigned t) {
    try {
      call_(job_, t);
    } catch (...) {
      errors_[t] = std::current_exception();
    }
  }

  void work(unsigned t) {
    std::uint64_t seen = 0;
    for (;;) {
      if (!spin([&] { return generation_.load(std::memory_order_acquire) != seen; }))
        for (std::uint64_t g; (g = generation_.load(std::memory_order_acquire)) == seen;)
          generation_.wait(g, std::memory_order_acquire);
      seen = generation_.load(std::memory_order_acquire);
      if (stop_.load(std::memory_order_relaxed)) return;
      guarded(t);
      if (busy_.fetch_sub(1, std::memory_order_acq_rel) == 1) busy_.notify_one();
    }
  }

  unsigned n_;
  std::vector<std::thread> workers_;
  std::vector<std::exception_ptr> errors_;
  std::atomic<std::uint64_t> generation_{0};
  std::atomic<unsigned> busy_{0};
  std::atomic<bool> stop_{false};
  void (*call_)(void*, unsigned) = nullptr;
  void* job_ = nullptr;
};

/// @brief A lazily created pool owned by one simulation's scratch. Copying a simulation gives
/// the copy no pool (it makes its own when it first steps), so two copies never share threads.
class pool_handle {
public:
  pool_handle() = default;
  pool_handle(const pool_handle&) {}
  pool_handle& operator=(const pool_handle&) { return *this; }
  pool_handle(pool_handle&&) noexcept = default;
  pool_handle& operator=(pool_handle&&) noexcept = default;

  thread_pool& get(unsigned threads) {
    if (!pool_ || pool_->size() != threads) pool_ = std::make_unique<thread_pool>(threads);
    return *pool_;
  }

private:
  std::unique_ptr<thread_pool> pool_;
};

namespace detail {

/// @brief Two threads share items [0, m): thread 0 takes them from the front, thread 1 from the
/// back, until they meet; take(k) is called once for every k. Each grab takes a third of what
/// is left (at least one item), so a phase costs about 2 log(m) grabs and the last ones are
/// single items. Where they meet follows the threads' speeds in this very call, so a thread
/// slowed by the machine (another process on its core) gets less work instead of holding the
/// other at the join, and each thread keeps nearly the same items from one call to the next
/// (the front, the back), so their data stay in its cache. A grab is one compare-and-swap on a
/// line both threads write: 60-80 ns between the two virtual CPUs here, or 230-280 ns when the
/// host places them far apart.
template <class Take>
void two_ended(thread_pool& pool, std::size_t m, Take&& take) {
  // front in the low 32 bits, back in the high 32 bits; m < 2^32 (at most 256 chunks or 64
  // blocks).
  std::atomic<std::uint64_t> ends{static_cast<std::uint64_t>(m) << 32};
  auto job = [&](unsigned t) {
    std::uint64_t e = ends.load(std::memory_order_relaxed);
    for (;;) {
      const std::uint64_t front = e & 0xffffffffu, back = e >> 32;
      if (front >= back) return;
      const std::uint64_t g = std::max<std::uint64_t>(1, (back - front) / 3);
      const std::uint64_t next = t == 0 ? e + g : e - (g << 32);
      // The exchange only hands out indices (each exactly once): the items' data are ordered by
      // the pool's join, so relaxed order suffices.
      if (!ends.compare_exchange_weak(e, next, std::memory_order_relaxed)) continue;
      const std::uint64_t first = t == 0 ? front : back - g;
      for (std::uint64_t k = first; k < first + g; ++k) take(static_cast<std::size_t>(k));
      e = ends.load(std::memory_order_relaxed);
    }
  };
  pool.run(job);
}

}  // namespace detail

/// @brief Call f(c) for every chunk c of colour `color` (c = color, color + colors, ...) on the
/// pool's threads. Two threads share the colour's chunks from both ends (detail::two_ended);
/// more threads get contiguous runs of equal weight (`weight(c)`, e.g. the chunk's pair count
/// or its measured time). Who computes a chunk never changes the result.
template <class F, class W>
void for_each_chunk(thread_pool& pool, const chunk_plan& plan, std::size_t color, F&& f,
                    W&& weight) {
  const unsigned T = pool.size();
  if (T == 1) {
    for (std::size_t c = color; c < plan.count; c += chunk_plan::colors) f(c);
    return;
  }
  // At most 64 chunks per colour (plan_chunks makes at most 256).
  std::array<std::size_t, 64> chunks{};
  std::size_t m = 0;
  for (std::size_t c = color; c < plan.count; c += chunk_plan::colors) chunks[m++] = c;
  if (T == 2) {
    detail::two_ended(pool, m, [&](std::size_t k) { f(chunks[k]); });
    return;
  }
  std::array<double, 64> wk{};
  double total = 0;
  for (std::size_t k = 0; k < m; ++k) {
    wk[k] = static_cast<double>(weight(chunks[k])) + 1.0;
    total += wk[k];
  }
  std::array<std::size_t, 257> first{};
  std::fill(first.begin(), first.begin() + T + 1, m);
  first[0] = 0;
  {
    // Each boundary at the chunk edge nearer to its share of the total weight.
    double acc = 0;
    unsigned t = 1;
    for (std::size_t k = 0; k < m && t < T; ++k) {
      while (t < T && acc + wk[k] >= total * t / T) {
        const double target = total * t / T;
        first[t++] = target - acc < acc + wk[k] - target ? k : k + 1;
      }
      acc += wk[k];
    }
  }
  auto job = [&](unsigned t) {
    for (std::size_t k = first[t]; k < first[t + 1]; ++k) f(chunks[k]);
  };
  pool.run(job);
}

/// @brief When each chunk was last finished, one cache line per chunk, for a schedule in which
/// threads wait on single chunks of each other instead of meeting at a join (the step's one-pass
/// schedule, sim/schedule.hpp). A chunk is done in run g when its stamp equals g (release on the
/// writer, acquire on the reader), so the stamps never need clearing. Copying gives empty stamps
/// (like pool_handle): a copy of a simulation shares nothing with the original.
class chunk_stamps {
public:
  chunk_stamps() = default;
  chunk_stamps(const chunk_stamps&) {}
  chunk_stamps& operator=(const chunk_stamps& other) {
    if (this != &other) {  // as a copy: empty
      slots_.reset();
      count_ = 0;
      run_ = 0;
    }
    return *this;
  }
  chunk_stamps(chunk_stamps&&) noexcept = default;
  chunk_stamps& operator=(chunk_stamps&&) noexcept = default;

  /// @brief Room for `count` chunks; returns the stamp of a new run (never seen before).
  std::uint64_t start(std::size_t count) {
    if (count > count_) {
      slots_ = std::make_unique<slot[]>(count);
      count_ = count;
    }
    return ++run_;
  }
  void publish(std::size_t c, std::uint64_t run) {
    slots_[c].v.store(run, std::memory_order_release);
  }
  bool done(std::size_t c, std::uint64_t run) const {
    return slots_[c].v.load(std::memory_order_acquire) == run;
  }
  std::size_t bytes() const { return count_ * sizeof(slot); }

private:
  struct alignas(64) slot {
    std::atomic<std::uint64_t> v{0};
  };
  std::unique_ptr<slot[]> slots_;
  std::size_t count_ = 0;
  std::uint64_t run_ = 0;
};

/// @brief Spin until ready() (true) or stop() (false): pause instructions, and after 200 us a
/// yield each round, so a waiter whose partner lost its core does not hold the other one.
template <class Ready, class Stop>
bool spin_until(Ready&& ready, Stop&& stop) {
  const auto t0 = std::chrono::steady_clock::now();
  for (;;) {
    for (int k = 0; k < 64; ++k) {
      if (ready()) return true;
      if (stop()) return false;
      detail::cpu_pause();
    }
    if (std::chrono::steady_clock::now() - t0 > std::chrono::microseconds(200))
      std::this_thread::yield();
  }
}

/// @brief Cut chunks [0, count) into T contiguous regions [first[t], first[t + 1]) of at least
/// `least` chunks each, region t's share of the total weight proportional to rate[t] (the work
/// per second its thread did last time), each boundary at the chunk edge nearer its target.
/// Needs count >= T * least.
template <class Weight>
void split_regions(std::size_t count, unsigned T, std::size_t least, const double* rate,
                   Weight&& weight, std::size_t* first) {
  double total = 0, rate_sum = 0;
  for (std::size_t c = 0; c < count; ++c) total += weight(c);
  for (unsigned t = 0; t < T; ++t) rate_sum += rate[t];
  first[0] = 0;
  double acc = 0, share = 0;
  std::size_t c = 0;
  for (unsigned t = 1; t < T; ++t) {
    share += rate[t - 1];
    const double target = total * share / rate_sum;
    while (c < count && acc + weight(c) < target) acc += weight(c++);
    // c is the chunk that crosses the target: cut before or after it, whichever is nearer.
    std::size_t cut = c;
    if (c < count && acc + weight(c) - target < target - acc) {
      acc += weight(c++);
      cut = c;
    }
    first[t] = cut;
  }
  first[T] = count;
  for (unsigned t = 1; t < T; ++t) first[t] = std::max(first[t], first[t - 1] + least);
  for (unsigned t = T - 1; t >= 1; --t) first[t] = std::min(first[t], first[t + 1] - least);
}

/// @brief The step's one-pass schedule runs with at most this many threads (more: the phased one).
inline constexpr unsigned max_pass_threads = 64;

/// @brief At most this many blocks (for_each_block), so per-block results fit a fixed array.
inline constexpr std::size_t max_blocks = 64;

/// @brief The particles of a block of for_each_block with more than one thread.
inline std::size_t block_size(std::size_t n) {
  return std::max<std::size_t>(512, (n + max_blocks - 1) / max_blocks);
}

/// @brief The number of parts for_each_block makes of n items on T threads.
inline std::size_t block_count(std::size_t n, unsigned T) {
  if (T <= 1 || n == 0) return 1;
  return (n + block_size(n) - 1) / block_size(n);
}

/// @brief Cut [0, n) into parts of consecutive indices, in ascending order, and call
/// f(k, begin, end) for each part k on the pool's threads: one part with one thread; with more,
/// blocks of max(512, n / 64) (shared from both ends with two threads, detail::two_ended; in
/// equal contiguous runs with more). Returns the number of parts, so that per-part results can
/// be merged in index order whoever computed them.
template <class F>
std::size_t for_each_block(thread_pool& pool, std::size_t n, F&& f) {
  const unsigned T = pool.size();
  if (T == 1 || n == 0) {
    f(std::size_t{0}, std::size_t{0}, n);
    return 1;
  }
  const std::size_t size = block_size(n);
  const std::size_t m = block_count(n, T);
  auto block = [&](std::size_t k) { f(k, k * size, std::min(n, (k + 1) * size)); };
  if (T == 2) {
    detail::two_ended(pool, m, block);
  } else {
    auto job = [&](unsigned t) {
      for (std::size_t k = m * t / T; k < m * (t + 1) / T; ++k) block(k);
    };
    pool.run(job);
  }
  return m;
}

}  // namespace rockdem::parallel
