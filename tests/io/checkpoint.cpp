// Tests of checkpoints and the atomic file writer: a run stopped at a snapshot or a checkpoint
// file and continued matches the uninterrupted run bit for bit (positions, velocities, spins,
// bond and contact histories, the crack log), with neighbour rebuilds and bond breakage on both
// sides of the stop; every kind of damaged file (each truncation length, flipped bytes, wrong
// magic, version or model, absurd counts, bad indices) is refused with one line naming the file;
// and the writer leaves either the old file or the new one, never a temporary. Run checkpoints:
// their sections round-trip and every damage is refused the same way; a compression test saved
// between two control intervals (simulation, rig, controller, run) and restored into a freshly
// built test goes on to the same end bit for bit, under rollback, servo and axial control.
#include "rockdem/io/checkpoint.hpp"

#include "rockdem/bond/none.hpp"
#include "rockdem/contact/none.hpp"
#include "rockdem/control/axial_strain.hpp"
#include "rockdem/control/rollback.hpp"
#include "rockdem/control/servo.hpp"
#include "rockdem/damping/local_cundall.hpp"
#include "rockdem/damping/none.hpp"
#include "rockdem/io/atomic_file.hpp"
#include "rockdem/lab/ucs.hpp"
#include "rockdem/lab/ucs_checkpoint.hpp"
#include "rockdem/sim/build.hpp"

#include <doctest/doctest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <concepts>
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
  // A shallow jaw (R = 1 km, its apex over the lattice's middle, its sides 9 nm lower at the
  // edge particles), so that the curvature travels too.
  top.point.x() = (side - 1) * radius;
  top.curvature = 1e-3;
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
    CHECK(same_bits(a.walls[k].curvature, b.walls[k].curvature));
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

// --- run checkpoints: sections, and a compression run resumed between two control intervals ----

namespace {

/// A run checkpoint with three small sections and a state section.
io::run_checkpoint sample_run_checkpoint() {
  io::run_checkpoint c;
  c.add("state", io::checkpoint_version, io::serialize(uninterrupted().at_stop));
  io::section_writer w;
  w(1.25, "x")(std::string("radial"), "name")(true, "flag")(std::uint64_t{7}, "n");
  c.add("first", 3, std::move(w).bytes());
  c.add("empty", 1, "");
  c.add("last", 1, "tail");
  return c;
}

std::string run_refusal(std::string_view bytes) {
  return message_of([&] { (void)io::parse_run_checkpoint(bytes, std::string(damaged)); });
}

/// The 51 mm x 143 mm specimen with 150 particles, Table 2 laws: small enough that a whole
/// radially controlled test to 70% past the peak takes a second or two.
lab::compression_test<paper_model> small_test() {
  lab::specimen_options o;
  o.particles = 150;
  const lab::packed_specimen pk = lab::pack_rectangle(o);
  return lab::make_compression_test<paper_model>(pk.packing, o.width, o.height, {}, {}, {}, 125);
}

lab::stop_options small_stop() {
  lab::stop_options s;
  s.post_peak_fraction = 0.7;
  return s;
}

/// Controllers set as lab::run_paper_ucs sets them (radial rate 0.1 /s, 1000-step intervals).
control::rollback<> radial_controller() {
  control::rollback<> c;
  c.rate = 0.1;
  c.interval = 1000;
  c.tolerance = 0.05;
  c.max_velocity = 10;
  c.initial_velocity = 0.1 * 0.143 / 0.3;
  return c;
}
control::servo<> servo_controller() {
  control::servo<> c;
  c.rate = 0.1;
  c.kp = 0.143 / (0.3 * 5e-4);
  c.ti = 4 * 5e-4;
  c.interval = 50;
  c.max_velocity = 10;
  return c;
}
control::axial_strain axial_controller() {
  control::axial_strain c;
  c.velocity = 0.1;
  return c;
}

template <class T>
std::string fields_of(const T& v) {
  io::section_writer w;
  w(v, "");
  return std::move(w).bytes();
}

/// Where a run ended: its state, rig and controller as bytes, and why it stopped.
struct run_end {
  std::string state, rig, controller;
  lab::stop_reason why{};
};

template <class Controller>
run_end end_of(const lab::compression_test<paper_model>& t, const Controller& c,
               lab::stop_reason why) {
  return {io::serialize(t.sim.st), fields_of(t.rig), fields_of(c), why};
}

/// The whole run from the start, with a checkpoint (as bytes) after every interval and the
/// interval's length in steps.
template <class Controller>
run_end run_saving(Controller c, std::vector<std::string>& saved,
                   std::vector<std::uint64_t>& lengths) {
  auto t = small_test();
  lab::compression_run run;
  std::uint64_t last_step = 0;
  const auto why = lab::run_compression(
      t, c, small_stop(), [](const auto&, const auto&) {}, run,
      [&](const auto& sim, const auto&, const lab::compression_run& now) {
        io::run_checkpoint k;
        lab::add_compression(k, t, c, now);
        saved.push_back(io::serialize(k));
        lengths.push_back(sim.st.step - last_step);
        last_step = sim.st.step;
      });
  return end_of(t, c, why);
}

/// A freshly built test and controller, restored from `bytes` and run to the end.
template <class Controller>
run_end resume(Controller c, const std::string& bytes, std::uint64_t& from_step) {
  auto t = small_test();
  lab::compression_run run;
  lab::load_compression(io::parse_run_checkpoint(bytes, "resume"), t, c, run);
  CHECK(run.started);
  from_step = t.sim.st.step;
  const auto why = lab::run_compression(
      t, c, small_stop(), [](const auto&, const auto&) {}, run,
      [](const auto&, const auto&, const auto&) {});
  return end_of(t, c, why);
}

}  // namespace

TEST_CASE("run checkpoints: sections round-trip, damage is refused with one line") {
  const io::run_checkpoint c = sample_run_checkpoint();
  const std::string good = io::serialize(c);
  const io::run_checkpoint back = io::parse_run_checkpoint(good, "sample");
  REQUIRE(back.sections.size() == 4);
  CHECK(io::serialize(back) == good);
  CHECK(back.get("last", 1) == "tail");
  CHECK(back.get("empty", 1).empty());
  {
    io::section_reader in(back, "first", 3);
    double x = 0;
    std::string name;
    bool flag = false;
    std::uint64_t n = 0;
    in(x)(name)(flag)(n);
    in.finish();
    CHECK(x == 1.25);
    CHECK(name == "radial");
    CHECK(flag);
    CHECK(n == 7);
  }
  // Layout: 24 header bytes, the sections, 8 checksum bytes.
  CHECK(std::string_view(good).substr(0, 8) == "RDEMRUNS");
  CHECK(get_u64(good, 16) == good.size() - 32);

  const auto refused = [](const std::string& msg, std::string_view words) {
    INFO(msg);
    CHECK(msg.starts_with("checkpoint damaged.ckpt"));
    CHECK(contains(msg, words));
    CHECK(!contains(msg, "\n"));
  };
  SUBCASE("every truncation") {
    for (std::size_t n = 0; n < good.size(); n += (n < 64 || n + 16 > good.size()) ? 1 : 97) {
      CAPTURE(n);
      refused(run_refusal(std::string_view(good).substr(0, n)), "truncated");
    }
  }
  SUBCASE("a flipped byte anywhere") {
    for (std::size_t k = 0; k < good.size(); k += (k < 64 || k + 16 > good.size()) ? 1 : 53) {
      CAPTURE(k);
      std::string bad = good;
      bad[k] = static_cast<char>(bad[k] ^ 0x10);
      const std::string msg = run_refusal(bad);
      if (k < 8)
        refused(msg, "bad magic");
      else if (k < 12)
        refused(msg, "format version");
      else if (k >= 16 && k < 24)
        refused(msg, get_u64(bad, 16) > get_u64(good, 16) ? "truncated" : "corrupted");
      else
        refused(msg, "corrupted (checksum mismatch)");
    }
  }
  SUBCASE("another container version, a state checkpoint, some other file") {
    std::string bad = good;
    bad[8] = 2;
    refused(run_refusal(bad), "format version 2, this build reads 1");
    refused(run_refusal(io::serialize(uninterrupted().at_stop)), "a state checkpoint");
    refused(run_refusal("step,time_s\n"), "not a rockdem run checkpoint (bad magic)");
  }
  SUBCASE("a missing section, another section version, a short or long section") {
    io::run_checkpoint named = back;
    named.source = std::string(damaged);
    refused(message_of([&] { (void)named.get("rig", 1); }), "no section 'rig'");
    refused(message_of([&] { (void)named.get("first", 1); }),
            "section 'first' has format version 3, this build reads 1");
    refused(message_of([&] {
              io::section_reader in(named, "last", 1);
              std::uint64_t v = 0;
              in(v, "v");
            }),
            "checkpoint damaged.ckpt, section last: truncated (v needs 8 bytes, 4 left)");
    refused(message_of([&] {
              io::section_reader in(named, "last", 1);
              std::uint8_t v = 0;
              in(v, "v");
              in.finish();
            }),
            "section last: corrupted (3 bytes after the last field)");
    refused(message_of([&] {
              io::section_reader in(named, "last", 1);  // 't' is not a bool
              bool v = false;
              in(v, "v");
            }),
            "corrupted (v is 116, not 0 or 1)");
  }
  SUBCASE("a damaged state section under a valid container") {
    io::run_checkpoint bad = back;
    bad.sections[0].bytes[100] ^= 0x01;
    refused(message_of([&] {
              (void)io::read_simulation<paper_model>(
                  io::parse_run_checkpoint(io::serialize(bad), std::string(damaged)));
            }),
            "checkpoint damaged.ckpt, section state: corrupted (checksum mismatch)");
  }
}

TEST_CASE("save and load: a run checkpoint file") {
  scratch_dir dir("run-checkpoint");
  const fs::path file = dir.path / "run.rdem";
  io::save_run_checkpoint(file, sample_run_checkpoint());
  CHECK(dir.names() == std::vector<std::string>{"run.rdem"});
  const io::run_checkpoint back = io::load_run_checkpoint(file);
  CHECK(back.source == file.string());
  CHECK(io::serialize(back) == io::serialize(sample_run_checkpoint()));
  std::string bytes = io::read_file(file);
  bytes.resize(bytes.size() / 2);
  io::write_file_atomically(file, bytes);
  CHECK(message_of([&] {
          (void)io::load_run_checkpoint(file);
        }).starts_with("checkpoint " + file.string() + ": truncated"));
}

TEST_CASE_TEMPLATE("a compression run restored between two intervals goes on bit for bit",
                   Controller, control::rollback<>, control::servo<>, control::axial_strain) {
  Controller c;
  if constexpr (std::same_as<Controller, control::rollback<>>)
    c = radial_controller();
  else if constexpr (std::same_as<Controller, control::servo<>>)
    c = servo_controller();
  else
    c = axial_controller();

  std::vector<std::string> saved;
  std::vector<std::uint64_t> lengths;
  const run_end whole = run_saving(c, saved, lengths);
  REQUIRE(saved.size() > 4);
  CHECK(whole.why == lab::stop_reason::post_peak);

  // Resume from a third of the way, from the last interval, and (for the rollback) from the first
  // interval after one that was cut short: then the controller's next interval length is not
  // its nominal one, which only its saved state knows.
  std::vector<std::size_t> from = {saved.size() / 3, saved.size() - 1};
  if constexpr (std::same_as<Controller, control::rollback<>>) {
    std::size_t cut = 0;
    for (std::size_t k = 1; k < lengths.size() && !cut; ++k)
      if (lengths[k] * 4 <= c.interval) cut = k;
    REQUIRE(cut > 0);  // the specimen's failure makes the rollback halve its interval
    from.push_back(cut);
    MESSAGE("rollback: " << saved.size() << " intervals, one of " << lengths[cut]
                         << " steps at interval " << cut);
  }
  for (const std::size_t k : from) {
    CAPTURE(k);
    std::uint64_t step = 0;
    const run_end resumed = resume(c, saved[k], step);
    CHECK(step > 0);
    CHECK(resumed.why == whole.why);
    // Compared as bytes (every double bit for bit); as bools, to keep binary out of the report.
    const bool same_rig = resumed.rig == whole.rig, same_state = resumed.state == whole.state;
    const bool same_controller = resumed.controller == whole.controller;
    CHECK(same_rig);
    CHECK(same_controller);
    CHECK(same_state);
  }
}

TEST_CASE("a compression checkpoint of another specimen is refused, and nothing is changed") {
  auto t = small_test();
  lab::specimen_options o;
  o.particles = 150;
  o.seed = 2;
  const lab::packed_specimen pk = lab::pack_rectangle(o);
  auto other = lab::make_compression_test<paper_model>(pk.packing, o.width, o.height, {}, {});
  io::run_checkpoint k;
  k.source = std::string(damaged);
  const control::rollback<> c = radial_controller();
  lab::add_compression(k, other, c, lab::compression_run{true, 3});
  const std::string before_state = io::serialize(t.sim.st), before_rig = fields_of(t.rig);
  lab::compression_run run;
  control::rollback<> d = c;
  const std::string msg = message_of([&] { lab::load_compression(k, t, d, run); });
  INFO(msg);
  CHECK(msg.starts_with("checkpoint damaged.ckpt: written for another specimen"));
  CHECK(io::serialize(t.sim.st) == before_state);
  CHECK(fields_of(t.rig) == before_rig);
  CHECK(!run.started);
}
