// Tests of checkpoints and the atomic file writer: a run stopped at a snapshot or a checkpoint
// file and continued matches the uninterrupted run bit for bit (positions, velocities, spins,
// bond and contact histories, the crack log), with neighbour rebuilds and bond breakage on both
// sides of the stop; every kind of damaged file (each truncation length, flipped bytes, wrong
// magic, version or model, absurd counts, bad indices) is refused with one line naming the file;
// and the writer leaves either the old file or the new one, never a temporary.
#include "rockdem/io/checkpoint.hpp"

#include "rockdem/bond/none.hpp"
#include "rockdem/contact/none.hpp"
#include "rockdem/damping/local_cundall.hpp"
#include "rockdem/damping/none.hpp"
#include "rockdem/io/atomic_file.hpp"
#include "rockdem/sim/build.hpp"

#include <doctest/doctest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace {

namespace fs = std::filesystem;
using namespace rockdem;

// The same laws without dashpots: its bond records are 16 bytes shorter, a different layout.
using undamped_model = model<bond::timoshenko_beam, contact::hertz_line<>, damping::none>;
static_assert(sizeof(bond_record<undamped_model>) != sizeof(bond_record<paper_model>));
static_assert(io::model_signature<undamped_model>() != io::model_signature<paper_model>());
// Layout-identical dampers share a signature on purpose (see model_signature).
static_assert(io::model_signature<
                  model<bond::timoshenko_beam, contact::hertz_line<>, damping::local_cundall>>() ==
              io::model_signature<undamped_model>());

constexpr double radius = 0.45e-3;  // m
constexpr int side = 10;
// Steps before the stop and after it. With the bonds below, about 20 bonds have broken at the
// stop and about 60 more break after it, and the small skin makes several rebuilds on each side.
constexpr std::uint64_t before = 1500, after = 1500;

/// A 10 x 10 triangular lattice of touching disks, every neighbour bonded, between a fixed
/// bottom platen and a top platen coming down at 0.05 m/s; both touch the outer rows.
template <class M>
simulation<M> lattice() {
  specimen_input in;
  const double row = std::sqrt(3.0) * radius;
  for (int j = 0; j < side; ++j)
    for (int i = 0; i < side; ++i) {
      in.x.push_back((2 * i + j % 2) * radius);
      in.y.push_back(j * row);
      in.r.push_back(radius);
    }
  const auto n = static_cast<index_t>(in.r.size());
  for (index_t a = 0; a < n; ++a)
    for (index_t b = a + 1; b < n; ++b)
      if (std::hypot(in.x[b] - in.x[a], in.y[b] - in.y[a]) < 2.02 * radius)
        in.bonds.emplace_back(a, b);
  boundary::platen bottom;
  bottom.point = vec2(0, -radius);
  bottom.normal = vec2(0, 1);
  boundary::platen top;
  top.point = vec2(0, (side - 1) * row + radius);
  top.normal = vec2(0, -1);
  top.velocity = vec2(0, -0.05);
  laws<M> law;
  law.bond.tensile_strength = 15.0e6;  // a quarter of Table 2's, so bonds break within the test
  law.bond.shear_strength = 60.0e6;
  settings config;
  config.skin = 2.0e-6;  // m; the default 0.2 r would not rebuild within the test
  return make_simulation<M>(in, {bottom, top}, law, config);
}

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

/// Every field of two states, compared with == and, for floating point, bit for bit (== alone
/// would take -0 for +0).
void require_identical(const state<paper_model>& a, const state<paper_model>& b) {
  const auto& p = a.particles;
  const auto& q = b.particles;
  REQUIRE(p.size() == q.size());
  int differ = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    differ += !(p.x[i] == q.x[i]) + !(p.v[i] == q.v[i]) + !(p.rot.omega[i] == q.rot.omega[i]) +
              !(p.rot.theta[i] == q.rot.theta[i]);
  CHECK(differ == 0);
  CHECK(same_bits(p.x, q.x));
  CHECK(same_bits(p.v, q.v));
  CHECK(same_bits(p.r, q.r));
  CHECK(same_bits(p.inv_mass, q.inv_mass));
  CHECK(same_bits(p.rot.theta, q.rot.theta));
  CHECK(same_bits(p.rot.omega, q.rot.omega));
  CHECK(same_bits(p.rot.inv_inertia, q.rot.inv_inertia));

  REQUIRE(a.bonds.size() == b.bonds.size());
  CHECK(same_bits(a.bonds, b.bonds));
  REQUIRE(a.contacts.size() == b.contacts.size());
  CHECK(same_bits(a.contacts, b.contacts));
  REQUIRE(a.wall_contacts.size() == b.wall_contacts.size());
  CHECK(same_bits(a.wall_contacts, b.wall_contacts));

  REQUIRE(a.walls.size() == b.walls.size());
  for (std::size_t k = 0; k < a.walls.size(); ++k) {
    CHECK(a.walls[k].point == b.walls[k].point);
    CHECK(a.walls[k].normal == b.walls[k].normal);
    CHECK(a.walls[k].velocity == b.walls[k].velocity);
    CHECK(a.walls[k].force == b.walls[k].force);
    CHECK(same_bits(a.walls[k].youngs_modulus, b.walls[k].youngs_modulus));
    CHECK(same_bits(a.walls[k].poissons_ratio, b.walls[k].poissons_ratio));
    CHECK(same_bits(a.walls[k].friction, b.walls[k].friction));
  }

  REQUIRE(a.log.cracks.size() == b.log.cracks.size());
  for (std::size_t k = 0; k < a.log.cracks.size(); ++k) {
    const bond::crack& c = a.log.cracks[k];
    const bond::crack& d = b.log.cracks[k];
    CHECK(same_bits(c.time, d.time));
    CHECK(c.step == d.step);
    CHECK(c.position == d.position);
    CHECK(c.a == d.a);
    CHECK(c.b == d.b);
    CHECK(c.mode == d.mode);
    CHECK(c.criterion == d.criterion);
    CHECK(same_bits(c.sigma, d.sigma));
    CHECK(same_bits(c.tau, d.tau));
    CHECK(same_bits(c.energy, d.energy));
  }
  CHECK(a.log.tensile == b.log.tensile);
  CHECK(a.log.shear == b.log.shear);
  CHECK(same_bits(a.log.energy, b.log.energy));

  CHECK(same_bits(a.x_at_rebuild, b.x_at_rebuild));
  CHECK(same_bits(a.wall_at_rebuild, b.wall_at_rebuild));
  CHECK(same_bits(a.time, b.time));
  CHECK(a.step == b.step);
  CHECK(a.rebuilds == b.rebuilds);
  CHECK(a.broken == b.broken);
}

/// The uninterrupted run, computed once, and the state at the stop.
struct reference {
  state<paper_model> at_stop, at_end;
};
const reference& uninterrupted() {
  static const reference ref = [] {
    simulation<paper_model> sim = lattice<paper_model>();
    run(sim, before);
    state<paper_model> stop = sim.st;
    run(sim, after);
    return reference{stop, sim.st};
  }();
  return ref;
}

/// A private scratch directory, removed with everything in it at the end of the test.
struct scratch_dir {
  fs::path path;
  explicit scratch_dir(const std::string& name)
      : path(fs::temp_directory_path() / ("rockdem-" + name + "-" + std::to_string(::getpid()))) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~scratch_dir() {
    std::error_code ec;
    fs::permissions(path, fs::perms::owner_all, fs::perm_options::add, ec);
    fs::remove_all(path, ec);
  }
  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const auto& e : fs::recursive_directory_iterator(path))
      out.push_back(fs::relative(e.path(), path).string());
    std::sort(out.begin(), out.end());
    return out;
  }
  bool has_temporaries() const {
    for (const std::string& n : names())
      if (n.find(".tmp-") != std::string::npos) return true;
    return false;
  }
};

std::string message_of(const auto& action) {
  try {
    action();
  } catch (const io_error& e) {
    return e.what();
  }
  return "(no io_error)";
}

constexpr std::string_view damaged = "damaged.ckpt";

/// What deserialize says of `bytes`; any exception but io_error escapes and fails the test.
std::string refusal(std::string_view bytes) {
  return message_of([&] { (void)io::deserialize<paper_model>(bytes, damaged); });
}

bool contains(std::string_view text, std::string_view part) {
  return text.find(part) != std::string_view::npos;
}

/// A refusal names the file and is one line.
void check_refused(const std::string& msg, std::string_view words) {
  INFO(msg);
  CHECK(msg.starts_with("checkpoint damaged.ckpt: "));
  CHECK(contains(msg, words));
  CHECK(!contains(msg, "\n"));
}

void put_u64(std::string& bytes, std::size_t at, std::uint64_t v) {
  std::memcpy(bytes.data() + at, &v, sizeof v);
}
std::uint64_t get_u64(const std::string& bytes, std::size_t at) {
  std::uint64_t v;
  std::memcpy(&v, bytes.data() + at, sizeof v);
  return v;
}
/// Recompute the checksum after a deliberate edit, to reach the checks behind it.
void reseal(std::string& bytes) {
  const std::size_t body = bytes.size() - io::checkpoint_checksum_size;
  put_u64(bytes, 20, body - io::checkpoint_header_size);
  put_u64(bytes, body, io::fnv1a_64(std::string_view(bytes).substr(0, body)));
}

}  // namespace

TEST_CASE("the uninterrupted reference run breaks bonds and rebuilds on both sides of the stop") {
  // Otherwise the continuation tests below would not exercise the crack log, the bond removal
  // or the contact-history merge.
  const reference& ref = uninterrupted();
  CHECK(ref.at_stop.broken > 0);
  CHECK(!ref.at_stop.log.cracks.empty());
  CHECK(ref.at_end.broken > ref.at_stop.broken);
  CHECK(ref.at_stop.rebuilds > 1);
  CHECK(ref.at_end.rebuilds > ref.at_stop.rebuilds);
  CHECK(!ref.at_stop.contacts.empty());
  CHECK(!ref.at_stop.wall_contacts.empty());
  CHECK(ref.at_end.step == before + after);

  SUBCASE("and is itself reproducible") {
    simulation<paper_model> sim = lattice<paper_model>();
    run(sim, before + after);
    require_identical(sim.st, ref.at_end);
  }
}

TEST_CASE("a restored in-memory snapshot continues bit for bit") {
  const reference& ref = uninterrupted();
  simulation<paper_model> sim = lattice<paper_model>();
  run(sim, before);
  const state<paper_model> snap = snapshot(sim);
  run(sim, after / 3);  // wander off, then roll back
  restore(sim, snap);
  require_identical(sim.st, ref.at_stop);
  run(sim, after);
  require_identical(sim.st, ref.at_end);
}

TEST_CASE("a checkpoint file loaded into a freshly built simulation continues bit for bit") {
  const reference& ref = uninterrupted();
  scratch_dir dir("checkpoint");
  const fs::path file = dir.path / "run.ckpt";
  {
    simulation<paper_model> sim = lattice<paper_model>();
    run(sim, before);
    io::save_checkpoint(file, sim);
    CHECK(io::read_file(file) == io::serialize(sim.st));
  }
  CHECK(dir.names() == std::vector<std::string>{"run.ckpt"});

  simulation<paper_model> fresh = lattice<paper_model>();
  io::load_checkpoint(file, fresh);
  require_identical(fresh.st, ref.at_stop);
  run(fresh, after);
  require_identical(fresh.st, ref.at_end);

  SUBCASE("the format round-trips every byte") {
    const std::string bytes = io::serialize(ref.at_end);
    CHECK(io::serialize(io::deserialize<paper_model>(bytes)) == bytes);
    // 28 header bytes + payload + 8 checksum bytes, as documented.
    CHECK(get_u64(bytes, 20) == bytes.size() - 36);
    CHECK(std::string_view(bytes).substr(0, 8) == "RDEMCKPT");
  }
}

TEST_CASE("a model without bonds, contacts or rotation round-trips too") {
  using bare = model<bond::none, contact::none, damping::none>;
  static_assert(!bare::rotational && !bare::has_bonds && !bare::has_contacts);
  state<bare> st;
  st.particles.x = {vec2(1, 2), vec2(-0.0, 3)};
  st.particles.v = {vec2(0.5, 0), vec2(0, -0.25)};
  st.particles.r = {0.1, 0.2};
  st.particles.inv_mass = {2.0, 4.0};
  st.x_at_rebuild = st.particles.x;
  st.log.cracks.push_back({});
  st.log.tensile = 1;
  st.time = 1.5e-3;
  st.step = 42;
  const std::string bytes = io::serialize(st);
  const state<bare> back = io::deserialize<bare>(bytes);
  CHECK(back.particles == st.particles);
  CHECK(std::signbit(back.particles.x[1].x()));
  CHECK(back.log.cracks.size() == 1);
  CHECK(back.step == 42);
  CHECK(io::serialize(back) == bytes);
  check_refused(refusal(bytes), "written by a different model");
}

TEST_CASE("damaged, foreign and mismatched checkpoints are refused with one line") {
  const std::string good = io::serialize(uninterrupted().at_stop);
  REQUIRE(good.size() > 1000);
  REQUIRE(refusal(good) == "(no io_error)");

  SUBCASE("every truncation: all short lengths, the header alone, a sample of the rest") {
    std::vector<std::size_t> lengths;
    for (std::size_t n = 0; n <= 64; ++n) lengths.push_back(n);
    for (std::size_t n = 65; n < good.size(); n += 37) lengths.push_back(n);
    for (std::size_t n = good.size() - 9; n < good.size(); ++n) lengths.push_back(n);
    for (const std::size_t n : lengths) {
      CAPTURE(n);
      check_refused(refusal(std::string_view(good).substr(0, n)), "truncated");
    }
  }

  SUBCASE("a flipped byte anywhere") {
    std::vector<std::size_t> where;
    for (std::size_t k = 0; k < io::checkpoint_header_size; ++k) where.push_back(k);
    for (std::size_t k = io::checkpoint_header_size; k < good.size(); k += 29) where.push_back(k);
    for (std::size_t k = good.size() - 8; k < good.size(); ++k) where.push_back(k);
    for (const std::size_t k : where)
      for (const int mask : {0x01, 0x80, 0xff}) {
        CAPTURE(k);
        CAPTURE(int(mask));
        std::string bad = good;
        bad[k] = static_cast<char>(bad[k] ^ mask);
        const std::string msg = refusal(bad);
        if (k < 8)
          check_refused(msg, "not a rockdem checkpoint (bad magic)");
        else if (k < 12)
          check_refused(msg, "format version");
        else if (k < 20)
          check_refused(msg, "corrupted (checksum mismatch)");  // the signature
        else if (k < 28)
          check_refused(msg, get_u64(bad, 20) > get_u64(good, 20) ? "truncated" : "corrupted");
        else
          check_refused(msg, "corrupted (checksum mismatch)");
      }
  }

  SUBCASE("wrong magic, or some other file") {
    std::string bad = good;
    bad[7] = 'X';
    check_refused(refusal(bad), "not a rockdem checkpoint (bad magic)");
    check_refused(refusal("x,y\n1,2\n"), "not a rockdem checkpoint (bad magic)");
    check_refused(refusal("RDEM"), "truncated");  // a prefix of the magic is a cut checkpoint
  }

  SUBCASE("another format version, older or newer") {
    for (const std::uint32_t version : {0u, 2u, 0xffffffffu}) {
      std::string bad = good;
      std::memcpy(bad.data() + 8, &version, sizeof version);
      const std::string msg = refusal(bad);
      check_refused(msg, "format version " + std::to_string(version) + ", this build reads 1");
      // The version is read before the rest of the header, whose layout it may change.
      check_refused(refusal(std::string_view(bad).substr(0, 12)), "format version");
    }
  }

  SUBCASE("a checkpoint of a different model, either way round") {
    simulation<undamped_model> other = lattice<undamped_model>();
    run(other, 10);
    check_refused(refusal(io::serialize(other.st)), "written by a different model");
    const std::string msg =
        message_of([&] { (void)io::deserialize<undamped_model>(good, damaged); });
    check_refused(msg, "written by a different model");
    // A signature changed on purpose and resealed is still caught, by the signature itself.
    std::string forged = good;
    put_u64(forged, 12, io::model_signature<undamped_model>());
    reseal(forged);
    check_refused(refusal(forged), "written by a different model");
  }

  SUBCASE("absurd counts are refused before anything is allocated") {
    // The payload starts with the count of particles.x. 2^62 elements would be 64 EiB: a
    // bad_alloc or length_error instead of io_error would fail this test.
    for (const std::uint64_t count :
         {std::uint64_t{1} << 62, ~std::uint64_t{0}, get_u64(good, 28) + 100000}) {
      std::string bad = good;
      put_u64(bad, io::checkpoint_header_size, count);
      reseal(bad);
      check_refused(refusal(bad), "truncated (particles.x claims");
    }
    // A count that fits but is wrong throws the rest out of step; it is still refused.
    std::string bad = good;
    put_u64(bad, io::checkpoint_header_size, get_u64(good, 28) + 1);
    reseal(bad);
    check_refused(refusal(bad), "");
  }

  SUBCASE("bytes after the checksum, or after the last field") {
    check_refused(refusal(good + '\0'), "corrupted");
    std::string longer = good;
    longer.insert(good.size() - 8, "junk");
    reseal(longer);
    check_refused(refusal(longer), "corrupted (4 payload bytes after the last field)");
  }

  SUBCASE("an index out of range, even under a valid checksum") {
    // particles: 7 arrays (x, v, r, inv_mass, theta, omega, inv_inertia), each a count and n
    // elements of 16, 16, 8, 8, 8, 8, 8 bytes; then the bond count and bond 0 = (a, b, ...).
    const std::size_t n = uninterrupted().at_stop.particles.size();
    const std::size_t bonds_at = io::checkpoint_header_size + 7 * 8 + 72 * n;
    REQUIRE(get_u64(good, bonds_at) == uninterrupted().at_stop.bonds.size());
    std::string bad = good;
    const index_t far = 5000;
    std::memcpy(bad.data() + bonds_at + 8 + sizeof(index_t), &far, sizeof far);
    reseal(bad);
    check_refused(refusal(bad), "inconsistent state (bond 0 joins particles");
  }
}

TEST_CASE("load_checkpoint names the file and leaves the simulation alone on error") {
  scratch_dir dir("checkpoint-errors");
  simulation<paper_model> sim = lattice<paper_model>();
  run(sim, 20);
  const std::string before_load = io::serialize(sim.st);
  const std::string good = io::serialize(uninterrupted().at_stop);
  const auto load = [&](const fs::path& file) {
    return message_of([&] { io::load_checkpoint(file, sim); });
  };

  const fs::path missing = dir.path / "missing.ckpt";
  std::string msg = load(missing);
  CHECK(msg == "cannot read " + missing.string() + ": No such file or directory");

  const fs::path header_only = dir.path / "header-only.ckpt";
  io::write_file_atomically(header_only, std::string_view(good).substr(0, 28));
  msg = load(header_only);
  CHECK(msg.starts_with("checkpoint " + header_only.string() + ": truncated"));

  const fs::path newer = dir.path / "newer.ckpt";
  std::string bytes = good;
  bytes[8] = 2;
  io::write_file_atomically(newer, bytes);
  CHECK(load(newer) == "checkpoint " + newer.string() + ": format version 2, this build reads 1");

  const fs::path flipped = dir.path / "flipped.ckpt";
  bytes = good;
  bytes[bytes.size() / 2] ^= 0x10;
  io::write_file_atomically(flipped, bytes);
  CHECK(load(flipped) == "checkpoint " + flipped.string() + ": corrupted (checksum mismatch)");

  CHECK(io::serialize(sim.st) == before_load);
}

TEST_CASE("write_file_atomically: whole files or none, and no temporaries left behind") {
  scratch_dir dir("atomic-file");
  const fs::path target = dir.path / "out.bin";
  std::string all_bytes;
  for (int c = 0; c < 256; ++c) all_bytes.push_back(static_cast<char>(c));

  SUBCASE("a new file holds exactly the bytes, NULs included") {
    io::write_file_atomically(target, all_bytes);
    CHECK(io::read_file(target) == all_bytes);
    io::write_file_atomically(dir.path / "empty", "");
    CHECK(io::read_file(dir.path / "empty").empty());
    CHECK(dir.names() == std::vector<std::string>{"empty", "out.bin"});
  }

  SUBCASE("an existing file is replaced whole, by a new file rather than in place") {
    io::write_file_atomically(target, std::string(100000, 'a'));
    const fs::path old_link = dir.path / "old-link";
    fs::create_hard_link(target, old_link);
    io::write_file_atomically(target, "short");
    CHECK(io::read_file(target) == "short");  // no tail of the longer old content
    // The old inode is untouched: a reader that had it open still sees the old file whole.
    CHECK(io::read_file(old_link) == std::string(100000, 'a'));
    CHECK(!dir.has_temporaries());
  }

  SUBCASE("a relative path writes into the working directory") {
    const fs::path cwd = fs::current_path();
    fs::current_path(dir.path);
    io::write_file_atomically("relative.txt", "here");
    fs::current_path(cwd);
    CHECK(io::read_file(dir.path / "relative.txt") == "here");
    CHECK(!dir.has_temporaries());
  }

  SUBCASE("a missing directory") {
    const fs::path file = dir.path / "no-such-dir" / "out.csv";
    CHECK(message_of([&] { io::write_file_atomically(file, "x"); }) ==
          "cannot write " + file.string() +
              ": creating the temporary file: No such file or directory");
    CHECK(dir.names().empty());
  }

  SUBCASE("a parent that is a file") {
    io::write_file_atomically(dir.path / "plain", "x");
    const fs::path file = dir.path / "plain" / "out.csv";
    const std::string msg = message_of([&] { io::write_file_atomically(file, "x"); });
    CHECK(msg.starts_with("cannot write " + file.string() + ": "));
    CHECK(contains(msg, "Not a directory"));
    CHECK(dir.names() == std::vector<std::string>{"plain"});
  }

  SUBCASE("a target that is a directory: the temporary was written, and is removed") {
    fs::create_directory(target);
    fs::path inside = target / "keep";
    io::write_file_atomically(inside, "kept");
    const std::string msg = message_of([&] { io::write_file_atomically(target, all_bytes); });
    CHECK(msg.starts_with("cannot write " + target.string() + ": renaming the temporary file: "));
    CHECK(!dir.has_temporaries());
    CHECK(fs::is_directory(target));
    CHECK(io::read_file(inside) == "kept");
  }

  SUBCASE("a directory without write permission") {
    const fs::path locked = dir.path / "locked";
    fs::create_directory(locked);
    io::write_file_atomically(locked / "old.csv", "old");
    fs::permissions(locked, fs::perms::owner_read | fs::perms::owner_exec);
    if (::geteuid() == 0) {
      MESSAGE("running as root, which may write anywhere: permission case not checked");
    } else {
      const fs::path file = locked / "old.csv";
      const std::string msg = message_of([&] { io::write_file_atomically(file, "new"); });
      CHECK(msg ==
            "cannot write " + file.string() + ": creating the temporary file: Permission denied");
      CHECK(io::read_file(file) == "old");
    }
    fs::permissions(locked, fs::perms::owner_all);
    CHECK(!dir.has_temporaries());
  }

  SUBCASE("read_file refuses what it cannot read") {
    const fs::path missing = dir.path / "missing";
    CHECK(message_of([&] { (void)io::read_file(missing); }) ==
          "cannot read " + missing.string() + ": No such file or directory");
    CHECK(message_of([&] { (void)io::read_file(dir.path); }) ==
          "cannot read " + dir.path.string() + ": Is a directory");
  }
}
