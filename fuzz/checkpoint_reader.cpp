// libFuzzer target: the checkpoint readers (io/checkpoint.hpp, and the paper_ucs section of
// lab/paper_ucs.hpp). A fuzzer cannot forge a checksum, so that its mutations reach the fields
// behind it the first byte picks how the rest is framed:
//   0  as it is: a whole state or run checkpoint, header and checksum included;
//   1  the payload of a state<paper_model> checkpoint, framed with a valid header and checksum;
//   2  the same for a model without bonds, contacts or rotation (other fields, other sizes);
//   3  the section count (4 bytes) and sections of a run checkpoint, framed likewise; a `state`
//      section in it is read with its own frame resealed, a `time_step` section is loaded into a
//      simulation, and a `paper_ucs` section is read as lab::read_paper_ucs_setup reads it.
// Bad input may only be refused with an io_error whose message is one line and begins
// "checkpoint "; a state that is accepted must serialize back to the very same bytes and hold
// nothing the engine cannot step (check_state). Anything else (another exception, a crash, a
// sanitizer report, a changed byte, a state check failed) aborts.
#include "rockdem/bond/none.hpp"
#include "rockdem/contact/none.hpp"
#include "rockdem/damping/none.hpp"
#include "rockdem/io/checkpoint.hpp"
#include "rockdem/lab/paper_ucs.hpp"
#include "rockdem/sim/build.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>

namespace {

using namespace rockdem;
using bare_model = model<bond::none, contact::none, damping::none>;

[[noreturn]] void fail(const char* what, std::string_view detail = {}) {
  std::fprintf(stderr, "checkpoint_reader: %s: %.*s\n", what, static_cast<int>(detail.size()),
               detail.data());
  std::abort();
}

void check_message(std::string_view msg) {
  for (const char c : msg)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) fail("message not on one line", msg);
  if (!msg.starts_with("checkpoint ")) fail("message does not name the checkpoint", msg);
}

void put_u32(std::string& out, std::uint32_t v) { out.append(reinterpret_cast<char*>(&v), 4); }
void put_u64(std::string& out, std::uint64_t v) { out.append(reinterpret_cast<char*>(&v), 8); }

/// A state checkpoint of model M around `payload`, its header and checksum valid.
template <class M>
std::string state_frame(std::string_view payload) {
  std::string out(io::checkpoint_magic);
  put_u32(out, io::checkpoint_version);
  put_u64(out, io::model_signature<M>());
  put_u64(out, payload.size());
  out.append(payload);
  put_u64(out, io::fnv1a_64(out));
  return out;
}

/// A run checkpoint around `body` (section count, then the sections), header and checksum valid.
std::string run_frame(std::string_view body) {
  std::uint32_t count = 0;
  if (body.size() >= 4) {
    std::memcpy(&count, body.data(), 4);
    body.remove_prefix(4);
  }
  std::string out(io::run_checkpoint_magic);
  put_u32(out, io::run_checkpoint_version);
  put_u32(out, count);
  put_u64(out, body.size());
  out.append(body);
  put_u64(out, io::fnv1a_64(out));
  return out;
}

bool finite(const vec2& v) { return std::isfinite(v.x()) && std::isfinite(v.y()); }

/// What the step kernels and the writers take for granted of an accepted state, beyond the
/// bond and contact indices the reader is documented to check: finite kinematics, positive
/// radii, non-negative inverse masses, cracks between particles that exist, with a mode and a
/// criterion of their enums, counted by the log's totals.
template <class M>
void check_state(const state<M>& st) {
  const auto& p = st.particles;
  const std::size_t n = p.x.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (!finite(p.x[i]) || !finite(p.v[i])) fail("a non-finite position or velocity accepted");
    if (!(p.r[i] > 0) || !std::isfinite(p.r[i])) fail("a radius <= 0 or non-finite accepted");
    if (!(p.inv_mass[i] >= 0) || !std::isfinite(p.inv_mass[i]))
      fail("a negative or non-finite inverse mass accepted");
  }
  if constexpr (M::log_type::enabled) {
    std::size_t tensile = 0;
    for (const bond::crack& c : st.log.cracks) {
      if (c.a >= n || c.b >= n) fail("a crack between particles that do not exist accepted");
      if (static_cast<unsigned>(c.mode) > 1 || static_cast<unsigned>(c.criterion) > 1)
        fail("a crack mode or criterion outside its enum accepted");
      tensile += c.mode == bond::crack_mode::tensile;
    }
    if (tensile != st.log.tensile || st.log.cracks.size() - tensile != st.log.shear)
      fail("crack totals that disagree with the cracks accepted");
  }
}

/// The state in `bytes`, or refused; what is accepted writes back the same bytes.
template <class M>
void read_state(std::string_view bytes) {
  try {
    const state<M> st = io::deserialize<M>(bytes, "fuzz.ckpt");
    if (io::serialize(st) != bytes) fail("a state read back does not write the same bytes");
    check_state(st);
  } catch (const io_error& e) {
    check_message(e.what());
  }
}

/// A simulation of two bonded disks to load `time_step` sections into.
simulation<paper_model> make_base() {
  specimen_input in;
  in.x = {0.0, 2e-3};
  in.y = {0.0, 0.0};
  in.r = {1e-3, 1e-3};
  in.bonds = {{0, 1}};
  return make_simulation<paper_model>(in, {}, laws<paper_model>{}, settings{});
}

void read_run(std::string_view bytes) {
  io::run_checkpoint c;
  try {
    c = io::parse_run_checkpoint(bytes, "fuzz.ckpt");
  } catch (const io_error& e) {
    check_message(e.what());
    return;
  }
  if (io::serialize(c) != bytes) fail("a run checkpoint read back does not write the same bytes");
  if (const io::checkpoint_section* s = c.find("state")) {
    const std::string_view inner = s->bytes;
    read_state<paper_model>(inner);
    // Past the inner frame too: its payload, resealed.
    constexpr std::size_t frame = io::checkpoint_header_size + io::checkpoint_checksum_size;
    if (inner.size() >= frame)
      read_state<paper_model>(
          state_frame<paper_model>(inner.substr(io::checkpoint_header_size, inner.size() - frame)));
  }
  static const simulation<paper_model> base = make_base();
  simulation<paper_model> sim = base;
  try {
    io::load_simulation(c, sim);
  } catch (const io_error& e) {
    check_message(e.what());
    // On error the simulation is left as it was.
    if (sim.dt != base.dt || sim.skin != base.skin || sim.st.step != base.st.step)
      fail("load_simulation changed the simulation before refusing");
  }
  try {
    (void)lab::read_paper_ucs_setup(c);
  } catch (const io_error& e) {
    check_message(e.what());
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string_view rest(reinterpret_cast<const char*>(data) + 1, size - 1);
  switch (data[0] % 4) {
    case 0:
      read_state<paper_model>(rest);
      read_state<bare_model>(rest);
      read_run(rest);
      break;
    case 1:
      read_state<paper_model>(state_frame<paper_model>(rest));
      break;
    case 2:
      read_state<bare_model>(state_frame<bare_model>(rest));
      break;
    default:
      read_run(run_frame(rest));
  }
  return 0;
}
