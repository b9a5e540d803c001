#pragma once
/// \file mpi_campaign.hpp
/// `mpirun -n K estgraph run graph.yaml` (docs/campaigns.md, "MPI and clusters"): the
/// CampaignDistribution over MPI. Built only with ESTGRAPH_MPI (OpenMPI: libopenmpi-dev), as the
/// module libestgraph_mpi.so beside libestgraph_framework.so, which start_mpi_campaign() loads:
/// processes that are not MPI ranks never map libmpi. Without ESTGRAPH_MPI start_mpi_campaign()
/// throws and built_with_mpi() is false.
///
/// Design: rank 0 runs --threads compute threads like a single process plus one serving thread
/// that answers the other ranks' requests (MPI_THREAD_SERIALIZED: on every rank one thread at a
/// time calls MPI). Waiting never spins: the serving thread and a rank waiting for its next batch
/// poll (MPI_Iprobe/MPI_Test) and sleep between polls, 20 µs growing to 1 ms, so that on a
/// machine with one core per rank the waiting costs the computing threads nothing (OpenMPI's
/// blocking calls busy-poll a core). Batches: jobs / (8 x ranks x threads), between 1 and 16;
/// 1 with --fail-fast.
///
/// When the launcher ends the job (mpirun does when a rank dies; srun with --kill-on-bad-exit)
/// it sends SIGTERM: a thread of every rank waits for it (sigwait; SIGTERM is blocked in all
/// other threads from MPI_Init on). Rank 0 prints one message naming the rank that died (a rank
/// on this host whose process is gone) and the runs lost (those in flight on each rank), and
/// ends with status 1; the staging folder stays as it is, the results folder as it was. The
/// other ranks end quietly (after 200 ms, so that rank 0 can tell who died first).

#include <memory>

#include "estgraph/framework/campaign_distribution.hpp"

namespace estgraph::framework {

/// Loads the MPI module, then MPI_Init_thread and the set-up of the ranks; MPI_Finalize when the
/// object goes. Throws Error if the module cannot be loaded (naming it and the loader's reason),
/// if MPI cannot start or does not provide MPI_THREAD_SERIALIZED. Once per process.
std::unique_ptr<CampaignDistribution> start_mpi_campaign();

}  // namespace estgraph::framework
