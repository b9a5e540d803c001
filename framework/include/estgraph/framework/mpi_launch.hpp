#pragma once
/// \file mpi_launch.hpp
/// Whether this process was started by an MPI launcher as one of several processes, read from
/// the variables the launchers put in each process's environment: OpenMPI's mpirun/mpiexec
/// (OMPI_COMM_WORLD_SIZE, OMPI_COMM_WORLD_RANK), and the PMI ones that MPICH's hydra and Slurm's
/// srun --mpi=pmi2 set (PMI_SIZE, PMI_RANK). An estgraph built without MPI refuses to run in
/// such a job: its K processes would each run the whole campaign into the same results folder.

#include <functional>
#include <string>

namespace estgraph::framework {

struct MpiLaunch {
  int processes = 1;     ///< 1: not started by an MPI launcher (or as a job of one process)
  int rank = -1;         ///< this process's rank if the launcher said, else -1
  std::string variable;  ///< the variable `processes` was read from, e.g. "OMPI_COMM_WORLD_SIZE=4"
};

/// `environment(name)`: the variable's value or null (std::getenv by default). A value that is
/// not a positive integer counts as absent.
MpiLaunch detect_mpi_launch(const std::function<const char*(const char*)>& environment = {});

/// The one-line refusal of an estgraph built without MPI started as several MPI processes.
std::string mpi_launch_without_mpi_message(const MpiLaunch& launch);

/// Why --isolate is refused in an MPI job: its workers are fork()ed, and every MPI process has
/// threads (the MPI library's; on rank 0 the one serving the other ranks), beside which a
/// fork() can leave a worker blocked for ever on a lock one of them held (isolated_run.hpp).
std::string mpi_isolate_message();

/// True if this estgraph was built with MPI (ESTGRAPH_MPI, mpi_campaign.hpp).
bool built_with_mpi();

}  // namespace estgraph::framework
