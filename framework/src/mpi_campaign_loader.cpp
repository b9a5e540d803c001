// start_mpi_campaign() and built_with_mpi() (mpi_campaign.hpp, mpi_launch.hpp). The MPI campaign
// itself lives in the module libestgraph_mpi.so beside this library (framework/mpi/): it is
// loaded only in an MPI job, so that a plain `estgraph run` or `validate` does not map libmpi,
// hwloc, libevent and PMIx at process start (~2 ms of the fixed cost, docs/performance.md).
#include <dlfcn.h>

#include <filesystem>
#include <string>

#include "estgraph/error.hpp"
#include "estgraph/framework/mpi_campaign.hpp"
#include "estgraph/framework/mpi_launch.hpp"

#ifndef ESTGRAPH_MPI_MODULE
#define ESTGRAPH_MPI_MODULE ""
#endif

namespace estgraph::framework {

bool built_with_mpi() { return ESTGRAPH_MPI_MODULE[0] != '\0'; }

namespace {

/// The folder of the library this function is in (libestgraph_framework.so): the module is
/// installed beside it, in the build tree as in an installation.
std::filesystem::path framework_library_folder() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<const void*>(&framework_library_folder), &info) == 0 || info.dli_fname == nullptr)
    throw Error("cannot locate libestgraph_framework.so to find the MPI module beside it (dladdr failed)");
  return std::filesystem::path(info.dli_fname).parent_path();
}

}  // namespace

std::unique_ptr<CampaignDistribution> start_mpi_campaign() {
  if (!built_with_mpi())
    throw Error("this estgraph was built without MPI (cmake -DESTGRAPH_MPI=ON with libopenmpi-dev installed)");
  const std::filesystem::path module = (framework_library_folder() / ESTGRAPH_MPI_MODULE).lexically_normal();
  std::error_code ignored;
  if (!std::filesystem::exists(module, ignored))
    throw Error("estgraph's MPI module " + module.string() +
                " is missing: it is installed with estgraph (cmake --install), reinstall estgraph");
  // RTLD_GLOBAL: OpenMPI's own components (dlopened by libmpi) resolve libmpi's symbols globally.
  // The module stays loaded for the life of the process: the campaign's MPI_Finalize runs in
  // its destructor, and MPI may not be initialised twice.
  void* handle = dlopen(module.c_str(), RTLD_NOW | RTLD_GLOBAL);
  if (handle == nullptr) {
    const char* why = dlerror();
    // dlerror() names the module or the library it could not find (e.g. libmpi.so.40).
    throw Error(std::string("cannot load estgraph's MPI module: ") + (why ? why : module.string()) +
                " (is OpenMPI installed? Debian: apt-get install openmpi-bin libopenmpi3)");
  }
  using Start = CampaignDistribution* (*)();
  auto start = reinterpret_cast<Start>(dlsym(handle, "estgraph_mpi_start_campaign"));
  if (start == nullptr)
    throw Error("estgraph's MPI module " + module.string() +
                " has no estgraph_mpi_start_campaign: it is not this estgraph's module (reinstall estgraph)");
  return std::unique_ptr<CampaignDistribution>(start());
}

}  // namespace estgraph::framework
