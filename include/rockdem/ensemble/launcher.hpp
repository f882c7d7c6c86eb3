#pragma once
/// @file
/// @brief Whether this process is one of the processes of an MPI launch (mpirun, mpiexec,
/// srun with PMI or PMIx), read from the environment the launchers set, without MPI itself:
/// a program built without MPI can then refuse to run as one of several copies, each of which
/// would do the whole job.

#include <cstdlib>
#include <string>

namespace rockdem::ensemble {

/// @brief True when an MPI launcher started this process (Open MPI's OMPI_COMM_WORLD_SIZE,
/// PMIx's PMIX_RANK, PMI's PMI_RANK or PMI_SIZE).
inline bool launched_by_mpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(v)) return true;
  return false;
}

/// @brief The number of processes of the launch where the launcher says it (Open MPI, PMI), 0
/// where it does not.
inline int launched_processes() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"})
    if (const char* n = std::getenv(v)) return std::atoi(n);
  return 0;
}

}  // namespace rockdem::ensemble
