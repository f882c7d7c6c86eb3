#pragma once
/// @file
/// @brief Umbrella header: the engine and the laws (particles, shapes, bonds, contacts, damping,
/// integration, neighbour search, platens, controllers, gauges, observers, the simulation, the
/// packing) and the laboratory tests (UCS, Brazilian, tension), on Eigen and the standard
/// library only (target rockdem::rockdem). Included on their own: the file formats and plots,
/// io/*.hpp (target rockdem::io, which adds nlohmann_json), the laboratory headers that read or
/// write files (lab/ucs_checkpoint.hpp, lab/paper_parameters.hpp and lab/paper_ucs.hpp, with
/// their config options and checkpoints; lab/summary.hpp, lab/calibration.hpp, with JSON), and
/// the Boost.Odeint adapter, integrate/external/odeint.hpp.

#include "rockdem/bond/none.hpp"
#include "rockdem/bond/parallel_bond.hpp"
#include "rockdem/bond/timoshenko_beam.hpp"
#include "rockdem/boundary/platen.hpp"
#include "rockdem/contact/hertz_line.hpp"
#include "rockdem/contact/linear_spring.hpp"
#include "rockdem/contact/none.hpp"
#include "rockdem/control/axial_strain.hpp"
#include "rockdem/control/concepts.hpp"
#include "rockdem/control/feedback.hpp"
#include "rockdem/control/rollback.hpp"
#include "rockdem/control/servo.hpp"
#include "rockdem/core/error.hpp"
#include "rockdem/core/particles.hpp"
#include "rockdem/core/types.hpp"
#include "rockdem/damping/critical_viscous.hpp"
#include "rockdem/damping/local_cundall.hpp"
#include "rockdem/damping/none.hpp"
#include "rockdem/integrate/leapfrog.hpp"
#include "rockdem/lab/brazilian.hpp"
#include "rockdem/lab/observed.hpp"
#include "rockdem/lab/rig.hpp"
#include "rockdem/lab/tension.hpp"
#include "rockdem/lab/ucs.hpp"
#include "rockdem/measure/curve.hpp"
#include "rockdem/measure/gauges.hpp"
#include "rockdem/neighbor/pairs.hpp"
#include "rockdem/observe/crack_log.hpp"
#include "rockdem/observe/energy_audit.hpp"
#include "rockdem/shape/disk.hpp"
#include "rockdem/sim/build.hpp"
#include "rockdem/sim/energy.hpp"
#include "rockdem/sim/memory.hpp"
#include "rockdem/sim/model.hpp"
#include "rockdem/sim/simulation.hpp"
#include "rockdem/sim/step.hpp"
#include "rockdem/sim/time_step.hpp"
#include "rockdem/specimen/constructive_packing.hpp"
