// The MPI campaign of an estgraph built without MPI (ESTGRAPH_MPI off or OpenMPI not found).
#include "estgraph/error.hpp"
#include "estgraph/framework/mpi_campaign.hpp"
#include "estgraph/framework/mpi_launch.hpp"

namespace estgraph::framework {

bool built_with_mpi() { return false; }

std::unique_ptr<CampaignDistribution> start_mpi_campaign() {
  throw Error("this estgraph was built without MPI (cmake -DESTGRAPH_MPI=ON with libopenmpi-dev installed)");
}

}  // namespace estgraph::framework
