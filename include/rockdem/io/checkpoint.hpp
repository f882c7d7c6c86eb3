#pragma once
/// @file
/// @brief Checkpoints: the whole state<M> of a run in a binary file, so that a run can stop and
/// go on later bit for bit as if it had never stopped.
///
/// File layout (version 1; every integer little-endian, `double` IEEE 754 binary64):
///
/// | offset | size | field                                                        |
/// |--------|------|--------------------------------------------------------------|
/// | 0      | 8    | magic `RDEMCKPT`                                             |
/// | 8      | 4    | format version, uint32 (= 1)                                 |
/// | 12     | 8    | model signature, uint64 (`model_signature<M>()`)             |
/// | 20     | 8    | payload length P, uint64                                     |
/// | 28     | P    | payload: the fields of state<M> in declaration order         |
/// | 28 + P | 8    | FNV-1a 64 of bytes [0, 28 + P), uint64                       |
///
/// In the payload a vector is its element count (uint64) then its elements. Bond, contact and
/// wall-contact records and `double` arrays are written as their raw object bytes (their padding
/// too, as it is in memory), which is why the model signature includes their sizes. Types that
/// hold Eigen vectors (positions, platens, cracks) are not trivially copyable and are written
/// field by field, each of the space's vectors as its components in order (x then y in the
/// plane). Fields absent from a model (no bonds, no contacts, no
/// rotation, no crack log) take no bytes.
///
/// Not in the file: the laws, the settings, the time step and the skin. They belong to the
/// simulation the state is loaded into, which the caller builds as the original was built.
///
/// A run checkpoint (`run_checkpoint`, below) wraps this file as its `state` section, beside the
/// time step and skin and whatever else a long run needs to go on (the rig, the controller, the
/// program's options): one file, one checksum, each part with its own version.

#include "rockdem/core/error.hpp"
#include "rockdem/io/atomic_file.hpp"
#include "rockdem/sim/simulation.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace rockdem::io {

// Raw record bytes are only portable between machines that agree on these.
static_assert(std::endian::native == std::endian::little,
              "checkpoints assume a little-endian host");
static_assert(std::numeric_limits<double>::is_iec559 && sizeof(double) == 8);
static_assert(sizeof(std::size_t) == 8, "the crack log's counters are written as 8 bytes");

/// @brief The format version this build writes and the only one it reads.
inline constexpr std::uint32_t checkpoint_version = 1;
/// @brief The first 8 bytes of every checkpoint.
inline constexpr std::string_view checkpoint_magic = "RDEMCKPT";
/// @brief Bytes before the payload: magic, version, signature, payload length.
inline constexpr std::size_t checkpoint_header_size = 8 + 4 + 8 + 8;
/// @brief Bytes of the trailing checksum.
inline constexpr std::size_t checkpoint_checksum_size = 8;

/// @brief FNV-1a, 64 bits (offset basis 14695981039346656037, prime 1099511628211), continuing
/// from `h`. Chosen over CRC-64 for needing no table; it detects every single-byte change, which
/// is what a checksum against disk and transfer errors is for. It is no defence against a forger.
constexpr std::uint64_t fnv1a_64(std::string_view bytes,
                                 std::uint64_t h = 14695981039346656037ull) {
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;
  }
  return h;
}

namespace detail {

constexpr std::uint64_t hash_u64(std::uint64_t h, std::uint64_t v) {
  for (int k = 0; k < 8; ++k) {
    h ^= (v >> (8 * k)) & 0xffu;
    h *= 1099511628211ull;
  }
  return h;
}

}  // namespace detail

/// @brief What a checkpoint of model M must agree on to be loadable: which state fields exist,
/// the byte sizes of the records written raw, and the integrator (whose velocities are at the
/// half step for leapfrog, a convention another scheme need not share).
///
/// It is a layout signature: two models whose states are laid out alike and mean the same (for
/// example damping::none and damping::local_cundall, which store nothing) share it, so a run
/// prepared with one damper can go on with another.
template <class M>
constexpr std::uint64_t model_signature() {
  std::uint64_t h = fnv1a_64("rockdem state layout");
  for (const bool flag : {M::rotational, M::has_bonds, M::has_contacts, M::tangential,
                          M::implicit_damping, static_cast<bool>(M::log_type::enabled)})
    h = detail::hash_u64(h, flag);
  for (const std::size_t size :
       {sizeof(bond_record<M>), sizeof(contact_record<M>), sizeof(wall_contact_record<M>),
        sizeof(bond::crack), sizeof(boundary::platen), sizeof(typename M::space::vector)})
    h = detail::hash_u64(h, size);
  return fnv1a_64(M::integrator::name, h);
}

namespace detail {

template <class T>
struct is_vector : std::false_type {};
template <class T, class A>
struct is_vector<std::vector<T, A>> : std::true_type {};

template <class T>
struct is_array : std::false_type {};
/// @brief A space's vector (core/space.hpp): a fixed-size Eigen column of doubles.
template <class T>
struct is_space_vector : std::false_type {};
template <int R, int O, int MR, int MC>
struct is_space_vector<Eigen::Matrix<double, R, 1, O, MR, MC>> : std::bool_constant<(R > 0)> {};
template <class T, std::size_t N>
struct is_array<std::array<T, N>> : std::true_type {};

template <class T>
struct is_particle_store : std::false_type {};
template <bool R, class S>
struct is_particle_store<particle_store<R, S>> : std::true_type {};

template <class T>
struct is_state : std::false_type {};
template <class M>
struct is_state<state<M>> : std::true_type {};

template <class S, class T>
concept same_unqualified = std::same_as<std::remove_const_t<S>, T>;
template <class S>
concept any_state = is_state<std::remove_const_t<S>>::value;
template <class S>
concept any_particle_store = is_particle_store<std::remove_const_t<S>>::value;

// The field lists. Each unpacks its type with a structured binding, which fails to compile when
// a field is added to the type: the checkpoint cannot silently leave out new state. The writer
// (const S) and the reader (S) go through the same list, so they agree on the order.

template <class Ar, any_state S>
void describe(Ar& ar, S& st) {
  auto& [particles, bonds, contacts, wall_contacts, walls, log, x_at_rebuild, wall_at_rebuild, time,
         step, rebuilds, broken] = st;
  ar(particles, "particles");
  ar(bonds, "bonds");
  ar(contacts, "contacts");
  ar(wall_contacts, "wall_contacts");
  ar(walls, "walls");
  ar(log, "log");
  ar(x_at_rebuild, "x_at_rebuild");
  ar(wall_at_rebuild, "wall_at_rebuild");
  ar(time, "time");
  ar(step, "step");
  ar(rebuilds, "rebuilds");
  ar(broken, "broken");
}

template <class Ar, any_particle_store S>
void describe(Ar& ar, S& p) {
  auto& [x, v, r, inv_mass, rot] = p;
  ar(x, "particles.x");
  ar(v, "particles.v");
  ar(r, "particles.r");
  ar(inv_mass, "particles.inv_mass");
  if constexpr (std::remove_const_t<S>::rotational) {
    auto& [theta, omega, inv_inertia] = rot;
    ar(theta, "particles.theta");
    ar(omega, "particles.omega");
    ar(inv_inertia, "particles.inv_inertia");
  }
}

template <class Ar, same_unqualified<observe::crack_log> S>
void describe(Ar& ar, S& log) {
  auto& [cracks, tensile, shear, energy] = log;
  ar(cracks, "log.cracks");
  ar(tensile, "log.tensile");
  ar(shear, "log.shear");
  ar(energy, "log.energy");
}

template <class Ar, same_unqualified<bond::crack> S>
void describe(Ar& ar, S& c) {
  auto& [time, step, position, a, b, mode, criterion, sigma, tau, energy] = c;
  ar(time, "crack.time");
  ar(step, "crack.step");
  ar(position, "crack.position");
  ar(a, "crack.a");
  ar(b, "crack.b");
  ar(mode, "crack.mode");
  ar(criterion, "crack.criterion");
  ar(sigma, "crack.sigma");
  ar(tau, "crack.tau");
  ar(energy, "crack.energy");
}

template <class Ar, same_unqualified<boundary::platen> S>
void describe(Ar& ar, S& w) {
  auto& [point, normal, velocity, youngs_modulus, poissons_ratio, friction, force, curvature] = w;
  ar(point, "platen.point");
  ar(normal, "platen.normal");
  ar(velocity, "platen.velocity");
  ar(youngs_modulus, "platen.youngs_modulus");
  ar(poissons_ratio, "platen.poissons_ratio");
  ar(friction, "platen.friction");
  ar(force, "platen.force");
  ar(curvature, "platen.curvature");
}

template <class T>
concept raw_bytes = std::is_trivially_copyable_v<T> && !std::is_empty_v<T>;

/// @brief Appends fields to `out`; with Count it only adds up their sizes (`wire_size`).
template <bool Count>
struct writer {
  std::string out;
  std::size_t count = 0;

  void put(const void* p, std::size_t n) {
    if constexpr (Count)
      count += n;
    else if (n > 0)  // an empty vector's data() may be null
      out.append(static_cast<const char*>(p), n);
  }

  template <class T>
  void operator()(const T& v, std::string_view) {
    if constexpr (std::is_empty_v<T>) {
      // absent from this model: empty_list, no_crack_log, rotation_fields<false>
    } else if constexpr (is_space_vector<T>::value) {
      double c[T::SizeAtCompileTime];
      for (int k = 0; k < T::SizeAtCompileTime; ++k) c[k] = v[k];
      put(c, sizeof c);
    } else if constexpr (is_vector<T>::value) {
      using E = typename T::value_type;
      const std::uint64_t n = v.size();
      put(&n, sizeof n);
      if constexpr (raw_bytes<E>)
        put(v.data(), v.size() * sizeof(E));
      else
        for (const E& e : v) (*this)(e, "");
    } else if constexpr (std::same_as<T, std::string>) {
      const std::uint64_t n = v.size();
      put(&n, sizeof n);
      put(v.data(), v.size());
    } else if constexpr (is_array<T>::value) {
      for (const auto& e : v) (*this)(e, "");
    } else if constexpr (std::same_as<T, bool>) {
      const std::uint8_t b = v ? 1 : 0;
      put(&b, sizeof b);
    } else if constexpr (std::is_arithmetic_v<T> || std::is_enum_v<T>) {
      put(&v, sizeof v);
    } else {
      static_assert(
          requires { describe(*this, v); },
          "no field list for this type: add a describe() overload in io/checkpoint.hpp");
      describe(*this, v);
    }
  }
};

/// @brief Bytes one element of a vector takes in the file. Exact for the types stored here
/// (none holds a vector); a type that did would get a lower bound, still safe for the checks.
template <class T>
std::size_t wire_size() {
  if constexpr (raw_bytes<T>) {
    return sizeof(T);
  } else if constexpr (is_space_vector<T>::value) {
    return T::SizeAtCompileTime * sizeof(double);  // T{} would leave the components uninitialised
  } else {
    writer<true> w;
    w(T{}, "");
    return w.count;
  }
}

/// @brief Reads fields back, refusing any read or count past the end of the payload before it
/// touches memory or allocates.
struct reader {
  std::string_view in;
  std::string_view source;

  [[noreturn]] void fail(const std::string& what) const {
    // Escaped: a name read from a damaged file may hold any byte, a newline too.
    throw io_error(detail::printable("checkpoint " + std::string(source) + ": " + what));
  }

  void get(void* p, std::size_t n, std::string_view name) {
    if (n > in.size())
      fail("truncated (" + std::string(name) + " needs " + std::to_string(n) + " bytes, " +
           std::to_string(in.size()) + " left)");
    if (n == 0) return;  // memcpy from or to null is undefined even for no bytes
    std::memcpy(p, in.data(), n);
    in.remove_prefix(n);
  }

  template <class T>
  void operator()(T& v, std::string_view name) {
    if constexpr (std::is_empty_v<T>) {
    } else if constexpr (is_space_vector<T>::value) {
      double c[T::SizeAtCompileTime];
      get(c, sizeof c, name);
      for (int k = 0; k < T::SizeAtCompileTime; ++k) v[k] = c[k];
    } else if constexpr (is_vector<T>::value) {
      using E = typename T::value_type;
      std::uint64_t n = 0;
      get(&n, sizeof n, name);
      const std::size_t each = wire_size<E>();
      if (n > in.size() / each)
        fail("truncated (" + std::string(name) + " claims " + std::to_string(n) + " elements of " +
             std::to_string(each) + " bytes, " + std::to_string(in.size()) + " bytes left)");
      v.resize(static_cast<std::size_t>(n));
      if constexpr (raw_bytes<E>)
        get(v.data(), v.size() * sizeof(E), name);
      else
        for (E& e : v) (*this)(e, name);
    } else if constexpr (std::same_as<T, std::string>) {
      std::uint64_t n = 0;
      get(&n, sizeof n, name);
      if (n > in.size())
        fail("truncated (" + std::string(name) + " claims " + std::to_string(n) + " bytes, " +
             std::to_string(in.size()) + " left)");
      v.assign(in.data(), static_cast<std::size_t>(n));
      in.remove_prefix(static_cast<std::size_t>(n));
    } else if constexpr (is_array<T>::value) {
      for (auto& e : v) (*this)(e, name);
    } else if constexpr (std::same_as<T, bool>) {
      std::uint8_t b = 0;  // a bool holding another byte would be undefined behaviour
      get(&b, sizeof b, name);
      if (b > 1)
        fail("corrupted (" + std::string(name) + " is " + std::to_string(b) + ", not 0 or 1)");
      v = b == 1;
    } else if constexpr (std::is_arithmetic_v<T> || std::is_enum_v<T>) {
      get(&v, sizeof v, name);
    } else {
      static_assert(
          requires { describe(*this, v); },
          "no field list for this type: add a describe() overload in io/checkpoint.hpp");
      describe(*this, v);
    }
  }
};

inline std::uint64_t load_u64(const char* p) {
  std::uint64_t v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

/// @brief Indices the step kernels follow without checking: a bad one would be out of bounds.
template <class M>
void check_consistent(const state<M>& st, const reader& r) {
  const auto& p = st.particles;
  const std::size_t n = p.x.size();
  const auto bad = [&](const std::string& what) { r.fail("inconsistent state (" + what + ")"); };
  const auto same_length = [&](std::size_t len, const char* name) {
    if (len != n)
      bad(std::string(name) + " has " + std::to_string(len) + " entries for " + std::to_string(n) +
          " particles");
  };
  same_length(p.v.size(), "particles.v");
  same_length(p.r.size(), "particles.r");
  same_length(p.inv_mass.size(), "particles.inv_mass");
  if constexpr (M::rotational) {
    same_length(p.rot.theta.size(), "particles.theta");
    same_length(p.rot.omega.size(), "particles.omega");
    same_length(p.rot.inv_inertia.size(), "particles.inv_inertia");
  }
  same_length(st.x_at_rebuild.size(), "x_at_rebuild");
  if (st.wall_at_rebuild.size() != st.walls.size())
    bad("wall_at_rebuild has " + std::to_string(st.wall_at_rebuild.size()) + " entries for " +
        std::to_string(st.walls.size()) + " platens");
  const auto check_pairs = [&](const auto& list, const char* name) {
    for (std::size_t k = 0; k < list.size(); ++k)
      if (list[k].a >= n || list[k].b >= n || list[k].a == list[k].b)
        bad(std::string(name) + " " + std::to_string(k) + " joins particles " +
            std::to_string(list[k].a) + " and " + std::to_string(list[k].b) + " of " +
            std::to_string(n));
  };
  if constexpr (M::has_bonds) check_pairs(st.bonds, "bond");
  if constexpr (M::has_contacts) {
    check_pairs(st.contacts, "contact");
    for (std::size_t k = 0; k < st.wall_contacts.size(); ++k)
      if (st.wall_contacts[k].wall >= st.walls.size() || st.wall_contacts[k].p >= n)
        bad("wall contact " + std::to_string(k) + " joins platen " +
            std::to_string(st.wall_contacts[k].wall) + " of " + std::to_string(st.walls.size()) +
            " and particle " + std::to_string(st.wall_contacts[k].p) + " of " + std::to_string(n));
  }
  // What the kernels and the writers (VTK, crack maps index by a crack's particles) assume.
  const auto finite = [](const auto& u) { return u.allFinite(); };
  for (std::size_t i = 0; i < n; ++i) {
    if (!finite(p.x[i]) || !finite(p.v[i]))
      bad("particle " + std::to_string(i) + " has a non-finite position or velocity");
    if (!(p.r[i] > 0) || !std::isfinite(p.r[i]) || !(p.inv_mass[i] >= 0) ||
        !std::isfinite(p.inv_mass[i]))
      bad("particle " + std::to_string(i) + " has radius " + rockdem::detail::format_value(p.r[i]) +
          " and inverse mass " + rockdem::detail::format_value(p.inv_mass[i]));
  }
  if constexpr (M::log_type::enabled) {
    std::size_t tensile = 0;
    for (std::size_t k = 0; k < st.log.cracks.size(); ++k) {
      const bond::crack& c = st.log.cracks[k];
      if (c.a >= n || c.b >= n || static_cast<unsigned>(c.mode) > 1 ||
          static_cast<unsigned>(c.criterion) > 1)
        bad("crack " + std::to_string(k) + " joins particles " + std::to_string(c.a) + " and " +
            std::to_string(c.b) + " of " + std::to_string(n) + ", mode " +
            std::to_string(static_cast<unsigned>(c.mode)) + ", criterion " +
            std::to_string(static_cast<unsigned>(c.criterion)));
      tensile += c.mode == bond::crack_mode::tensile;
    }
    if (tensile != st.log.tensile || st.log.cracks.size() - tensile != st.log.shear)
      bad("the crack log counts " + std::to_string(st.log.tensile) + " tensile and " +
          std::to_string(st.log.shear) + " shear cracks, its list " + std::to_string(tensile) +
          " and " + std::to_string(st.log.cracks.size() - tensile));
  }
}

}  // namespace detail

/// @brief The state as a checkpoint (the layout of this file's header comment).
template <class M>
std::string serialize(const state<M>& st) {
  static_assert(std::is_trivially_copyable_v<bond_record<M>> &&
                    std::is_trivially_copyable_v<contact_record<M>> &&
                    std::is_trivially_copyable_v<wall_contact_record<M>>,
                "records are written as raw bytes: every law state_type must be trivially "
                "copyable (no Eigen members; store doubles)");
  detail::writer<false> w;
  w.out.append(checkpoint_magic);
  w.put(&checkpoint_version, sizeof checkpoint_version);
  const std::uint64_t signature = model_signature<M>();
  w.put(&signature, sizeof signature);
  const std::uint64_t unknown_length = 0;
  w.put(&unknown_length, sizeof unknown_length);
  w(st, "");
  const std::uint64_t length = w.out.size() - checkpoint_header_size;
  std::memcpy(w.out.data() + checkpoint_header_size - 8, &length, sizeof length);
  const std::uint64_t sum = fnv1a_64(w.out);
  w.put(&sum, sizeof sum);
  return std::move(w.out);
}

/// @brief The state of a checkpoint written by `serialize<M>`. Every field is checked before it
/// is used: magic, version, length, checksum, model signature, each count against the bytes
/// left, and the particle indices of bonds and contacts.
/// @param source names the data in error messages (the file, for load_checkpoint).
/// @throws io_error "checkpoint <source>: ..." saying what is wrong, on one line.
template <class M>
state<M> deserialize(std::string_view bytes, std::string_view source = "(in memory)") {
  detail::reader r{bytes, source};
  const std::size_t size = bytes.size();
  // A prefix of the magic is a truncated checkpoint; anything else is some other file.
  if (bytes.substr(0, checkpoint_magic.size()) !=
      checkpoint_magic.substr(0, std::min(size, checkpoint_magic.size())))
    r.fail("not a rockdem checkpoint (bad magic)");
  // The version comes first: a different version may lay out everything after it differently.
  if (size >= 12) {
    std::uint32_t version;
    std::memcpy(&version, bytes.data() + 8, sizeof version);
    if (version != checkpoint_version)
      r.fail("format version " + std::to_string(version) + ", this build reads " +
             std::to_string(checkpoint_version));
  }
  constexpr std::size_t frame = checkpoint_header_size + checkpoint_checksum_size;
  if (size < frame)
    r.fail("truncated (" + std::to_string(size) + " bytes, the header and checksum alone take " +
           std::to_string(frame) + ")");
  const std::uint64_t length = detail::load_u64(bytes.data() + 20);
  if (length != size - frame)
    r.fail((length > size - frame ? "truncated (" : "corrupted (") + std::to_string(size) +
           " bytes, the header says " +
           (length > std::numeric_limits<std::uint64_t>::max() - frame
                ? std::string("more than 2^64")
                : std::to_string(length + frame)) +
           ")");
  // Before the signature: a damaged signature is damage, not a different model.
  if (fnv1a_64(bytes.substr(0, size - checkpoint_checksum_size)) !=
      detail::load_u64(bytes.data() + size - checkpoint_checksum_size))
    r.fail("corrupted (checksum mismatch)");
  const std::uint64_t signature = detail::load_u64(bytes.data() + 12);
  if (signature != model_signature<M>()) {
    char text[64];
    std::snprintf(text, sizeof text, "%016llx, this model's is %016llx",
                  static_cast<unsigned long long>(signature),
                  static_cast<unsigned long long>(model_signature<M>()));
    r.fail("written by a different model (model signature " + std::string(text) + ")");
  }

  r.in = bytes.substr(checkpoint_header_size, static_cast<std::size_t>(length));
  state<M> st;
  r(st, "");
  if (!r.in.empty())
    r.fail("corrupted (" + std::to_string(r.in.size()) + " payload bytes after the last field)");
  detail::check_consistent(st, r);
  return st;
}

/// @brief Write the simulation's state to `path`, atomically (io/atomic_file.hpp): an
/// interrupted save leaves the previous checkpoint intact.
/// @throws io_error naming `path` when it cannot be written.
template <class M>
void save_checkpoint(const std::filesystem::path& path, const simulation<M>& sim) {
  write_file_atomically(path, serialize(sim.st));
}

/// @brief Replace `sim.st` with the state saved in `path`; stepping `sim` then continues that run
/// bit for bit. `sim` must have been built as the saved run was (same laws, settings and time
/// step: they are not in the file). On error `sim` is left unchanged.
/// @throws io_error "checkpoint <path>: ..." when the file is missing, not a checkpoint, of
/// another format version or model, truncated or corrupted.
template <class M>
void load_checkpoint(const std::filesystem::path& path, simulation<M>& sim) {
  sim.st = deserialize<M>(read_file(path), path.string());
  sim.work.forget_state();  // another state: the next step examines it afresh
}

// --- run checkpoints: named, versioned sections
// ---------------------------------------------------

/// @brief The first 8 bytes of every run checkpoint.
inline constexpr std::string_view run_checkpoint_magic = "RDEMRUNS";
/// @brief The container version this build writes and the only one it reads.
inline constexpr std::uint32_t run_checkpoint_version = 1;
/// @brief Bytes before the sections: magic, version, section count, length of the sections.
inline constexpr std::size_t run_checkpoint_header_size = 8 + 4 + 4 + 8;

/// @brief One part of a run checkpoint: what a component needs to go on (the simulation state,
/// the rig, the controller, a program's options), with its own format version.
struct checkpoint_section {
  std::string name;
  std::uint32_t version = 1;
  std::string bytes;
};

/// @brief Everything a long run needs to go on where it stopped, as named, versioned sections,
/// so that each component saves and checks its own part and a new component adds a section
/// without touching the others. In a file (`save_run_checkpoint`):
///
/// | offset | size | field                                                        |
/// |--------|------|--------------------------------------------------------------|
/// | 0      | 8    | magic `RDEMRUNS`                                             |
/// | 8      | 4    | container version, uint32 (= 1)                              |
/// | 12     | 4    | section count N, uint32                                      |
/// | 16     | 8    | length L of the sections, uint64                             |
/// | 24     | L    | N sections, each: name length (uint32), name, version        |
/// |        |      | (uint32), payload length P (uint64), P payload bytes         |
/// | 24 + L | 8    | FNV-1a 64 of bytes [0, 24 + L), uint64                       |
///
/// Sections written by this library: `state` (the state<M> checkpoint above, whole, with its own
/// version, model signature and checksum), `time_step` (dt and skin, which state<M> leaves out),
/// and the laboratory's `rig`, `controller`, `compression_run` and `paper_ucs` (lab/ucs.hpp,
/// lab/paper_ucs.hpp). Payloads are fields in the encoding of the state payload (section_writer).
struct run_checkpoint {
  std::string source = "(in memory)";  ///< names the checkpoint in error messages (its file)
  std::vector<checkpoint_section> sections;

  [[noreturn]] void fail(const std::string& what) const {
    throw io_error(detail::printable("checkpoint " + source + ": " + what));  // one line
  }
  /// @brief Add a section; a name may appear once.
  void add(std::string name, std::uint32_t version, std::string bytes) {
    if (find(name)) throw std::logic_error("run checkpoint: section '" + name + "' added twice");
    sections.push_back({std::move(name), version, std::move(bytes)});
  }
  const checkpoint_section* find(std::string_view name) const {
    for (const auto& s : sections)
      if (s.name == name) return &s;
    return nullptr;
  }
  /// @brief The payload of section `name`, which must be there in format `version`.
  /// @throws io_error naming the checkpoint and the section otherwise.
  std::string_view get(std::string_view name, std::uint32_t version) const {
    const checkpoint_section* s = find(name);
    if (!s) fail("no section '" + std::string(name) + "' (not written by this program?)");
    if (s->version != version)
      fail("section '" + std::string(name) + "' has format version " + std::to_string(s->version) +
           ", this build reads " + std::to_string(version));
    return s->bytes;
  }
};

/// @brief Fields into the payload of a section, encoded as the state payload is: arithmetic
/// values as their bytes, bool as one byte, a space's vector as its components, a vector or string
/// as its count then its elements, a std::array as its elements, and any other type through the
/// field list its `describe(ar, value)` gives (an overload found by argument-dependent lookup).
class section_writer {
public:
  template <class T>
  section_writer& operator()(const T& v, std::string_view name = "") {
    w_(v, name);
    return *this;
  }
  std::string bytes() && { return std::move(w_.out); }

private:
  detail::writer<false> w_;
};

/// @brief Fields back out of the payload of section `name` (format `version`), each checked
/// against the bytes left; `finish` refuses bytes after the last field. Errors are io_errors
/// "checkpoint <source>, section <name>: ...".
class section_reader {
public:
  section_reader(const run_checkpoint& c, std::string_view name, std::uint32_t version)
      : source_(c.source + ", section " + std::string(name)), r_{c.get(name, version), source_} {}
  section_reader(const section_reader&) = delete;  // r_ views source_
  section_reader& operator=(const section_reader&) = delete;

  template <class T>
  section_reader& operator()(T& v, std::string_view name = "") {
    r_(v, name);
    return *this;
  }
  void finish() const {
    if (!r_.in.empty())
      fail("corrupted (" + std::to_string(r_.in.size()) + " bytes after the last field)");
  }
  [[noreturn]] void fail(const std::string& what) const { r_.fail(what); }

private:
  std::string source_;
  detail::reader r_;
};

/// @brief The run checkpoint as bytes (the layout of run_checkpoint's comment).
inline std::string serialize(const run_checkpoint& c) {
  detail::writer<false> w;
  w.out.append(run_checkpoint_magic);
  w.put(&run_checkpoint_version, sizeof run_checkpoint_version);
  const auto count = static_cast<std::uint32_t>(c.sections.size());
  w.put(&count, sizeof count);
  const std::uint64_t unknown_length = 0;
  w.put(&unknown_length, sizeof unknown_length);
  for (const checkpoint_section& s : c.sections) {
    const auto name_length = static_cast<std::uint32_t>(s.name.size());
    w.put(&name_length, sizeof name_length);
    w.put(s.name.data(), s.name.size());
    w.put(&s.version, sizeof s.version);
    const std::uint64_t length = s.bytes.size();
    w.put(&length, sizeof length);
    w.put(s.bytes.data(), s.bytes.size());
  }
  const std::uint64_t length = w.out.size() - run_checkpoint_header_size;
  std::memcpy(w.out.data() + run_checkpoint_header_size - 8, &length, sizeof length);
  const std::uint64_t sum = fnv1a_64(w.out);
  w.put(&sum, sizeof sum);
  return std::move(w.out);
}

/// @brief The sections of a run checkpoint written by `serialize`: magic, version, length and
/// checksum are checked first, then each section header against the bytes left. What the
/// sections hold is checked by whoever reads them.
/// @throws io_error "checkpoint <source>: ..." saying what is wrong, on one line.
inline run_checkpoint parse_run_checkpoint(std::string_view bytes,
                                           std::string source = "(in memory)") {
  run_checkpoint c;
  c.source = std::move(source);
  detail::reader r{bytes, c.source};
  const std::size_t size = bytes.size();
  const std::string_view magic = run_checkpoint_magic;
  if (bytes.substr(0, magic.size()) != magic.substr(0, std::min(size, magic.size())))
    r.fail(bytes.substr(0, checkpoint_magic.size()) == checkpoint_magic
               ? "a state checkpoint (io::load_checkpoint), not a run checkpoint"
               : "not a rockdem run checkpoint (bad magic)");
  if (size >= 12) {
    std::uint32_t version;
    std::memcpy(&version, bytes.data() + 8, sizeof version);
    if (version != run_checkpoint_version)
      r.fail("format version " + std::to_string(version) + ", this build reads " +
             std::to_string(run_checkpoint_version));
  }
  constexpr std::size_t frame = run_checkpoint_header_size + checkpoint_checksum_size;
  if (size < frame)
    r.fail("truncated (" + std::to_string(size) + " bytes, the header and checksum alone take " +
           std::to_string(frame) + ")");
  const std::uint64_t length = detail::load_u64(bytes.data() + 16);
  if (length != size - frame)
    r.fail((length > size - frame ? "truncated (" : "corrupted (") + std::to_string(size) +
           " bytes, the header says " +
           (length > std::numeric_limits<std::uint64_t>::max() - frame
                ? std::string("more than 2^64")
                : std::to_string(length + frame)) +
           ")");
  if (fnv1a_64(bytes.substr(0, size - checkpoint_checksum_size)) !=
      detail::load_u64(bytes.data() + size - checkpoint_checksum_size))
    r.fail("corrupted (checksum mismatch)");
  std::uint32_t count;
  std::memcpy(&count, bytes.data() + 12, sizeof count);
  r.in = bytes.substr(run_checkpoint_header_size, static_cast<std::size_t>(length));
  for (std::uint32_t k = 0; k < count; ++k) {
    checkpoint_section s;
    std::uint32_t name_length = 0;
    r.get(&name_length, sizeof name_length, "section name");
    if (name_length > r.in.size()) r.fail("truncated (section " + std::to_string(k) + "'s name)");
    s.name.assign(r.in.data(), name_length);
    r.in.remove_prefix(name_length);
    r.get(&s.version, sizeof s.version, "section version");
    std::uint64_t n = 0;
    r.get(&n, sizeof n, "section length");
    if (n > r.in.size())
      r.fail("truncated (section '" + s.name + "' claims " + std::to_string(n) + " bytes, " +
             std::to_string(r.in.size()) + " left)");
    s.bytes.assign(r.in.data(), static_cast<std::size_t>(n));
    r.in.remove_prefix(static_cast<std::size_t>(n));
    if (c.find(s.name)) r.fail("corrupted (section '" + s.name + "' appears twice)");
    c.sections.push_back(std::move(s));
  }
  if (!r.in.empty())
    r.fail("corrupted (" + std::to_string(r.in.size()) + " bytes after the last section)");
  return c;
}

/// @brief Write `c` to `path` atomically (io/atomic_file.hpp): a run killed while saving leaves
/// the previous checkpoint whole.
inline void save_run_checkpoint(const std::filesystem::path& path, const run_checkpoint& c) {
  write_file_atomically(path, serialize(c));
}

/// @brief Read and check the run checkpoint at `path`; its `source` is the path.
/// @throws io_error naming `path` when it is missing, not a run checkpoint, of another format
/// version, truncated or corrupted.
inline run_checkpoint load_run_checkpoint(const std::filesystem::path& path) {
  return parse_run_checkpoint(read_file(path), path.string());
}

/// @brief Add the simulation to a run checkpoint: its state (section `state`, the state<M>
/// checkpoint whole) and the time step and skin in use (section `time_step`).
template <class M>
void add_simulation(run_checkpoint& c, const simulation<M>& sim) {
  c.add("state", checkpoint_version, serialize(sim.st));
  section_writer w;
  w(sim.dt, "dt")(sim.skin, "skin");
  c.add("time_step", 1, std::move(w).bytes());
}

/// @brief What `add_simulation` saved: the state, the time step and the skin.
template <class M>
struct saved_simulation {
  state<M> st;
  double dt = 0;    ///< s
  double skin = 0;  ///< m
};

/// @brief Read back what `add_simulation` saved, every field checked.
/// @throws io_error naming the checkpoint and the section.
template <class M>
saved_simulation<M> read_simulation(const run_checkpoint& c) {
  saved_simulation<M> s{
      deserialize<M>(c.get("state", checkpoint_version), c.source + ", section state")};
  section_reader r(c, "time_step", 1);
  r(s.dt, "dt")(s.skin, "skin");
  r.finish();
  if (!(s.dt > 0) || !std::isfinite(s.dt) || !(s.skin >= 0) || !std::isfinite(s.skin))
    r.fail("corrupted (time step " + std::to_string(s.dt) + " s, skin " + std::to_string(s.skin) +
           " m)");
  return s;
}

/// @brief Replace the state, time step and skin of `sim` with those saved by `add_simulation`.
/// `sim` must have the laws and settings of the saved run (they are not saved). On error `sim`
/// is left unchanged.
/// @throws io_error naming the checkpoint and the section.
template <class M>
void load_simulation(const run_checkpoint& c, simulation<M>& sim) {
  saved_simulation<M> s = read_simulation<M>(c);
  sim.st = std::move(s.st);
  sim.work.forget_state();  // another state: the next step examines it afresh
  sim.dt = s.dt;
  sim.skin = s.skin;
}

}  // namespace rockdem::io
