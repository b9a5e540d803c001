#include "estgraph/framework/mpi_launch.hpp"

#include <cstdlib>
#include <utility>

namespace estgraph::framework {

namespace {

int positive_integer(const char* text) {
  if (text == nullptr || *text == '\0') return 0;
  long value = 0;
  for (const char* p = text; *p != '\0'; ++p) {
    if (*p < '0' || *p > '9' || value > 1'000'000) return 0;
    value = value * 10 + (*p - '0');
  }
  return value > 0 && value <= 1'000'000 ? static_cast<int>(value) : 0;
}

int rank_value(const char* text) {
  if (text != nullptr && text[0] == '0' && text[1] == '\0') return 0;
  const int v = positive_integer(text);
  return v > 0 ? v : -1;
}

}  // namespace

MpiLaunch detect_mpi_launch(const std::function<const char*(const char*)>& environment) {
  const auto get = [&](const char* name) -> const char* { return environment ? environment(name) : std::getenv(name); };
  const std::pair<const char*, const char*> launchers[] = {{"OMPI_COMM_WORLD_SIZE", "OMPI_COMM_WORLD_RANK"},
                                                           {"PMI_SIZE", "PMI_RANK"}};
  MpiLaunch launch;
  for (const auto& [size_name, rank_name] : launchers) {
    const int size = positive_integer(get(size_name));
    if (size == 0) continue;
    launch.processes = size;
    launch.rank = rank_value(get(rank_name));
    launch.variable = std::string(size_name) + "=" + get(size_name);
    break;
  }
  return launch;
}

std::string mpi_launch_without_mpi_message(const MpiLaunch& launch) {
  return "this estgraph was started as one of " + std::to_string(launch.processes) + " MPI processes (" +
         launch.variable +
         ") but was built without MPI, so each process would run the whole campaign into the same results folder; "
         "rebuild with MPI (install libopenmpi-dev: scripts/install-dependencies.sh; cmake -DESTGRAPH_MPI=ON) or run "
         "one process with --threads N";
}

std::string mpi_isolate_message() {
  return "--isolate cannot be used in an MPI job: its worker processes are forked, and every MPI process has "
         "threads of the MPI library beside which a fork() can leave a worker blocked for ever; run the MPI "
         "job without --isolate, or crash-isolated campaigns in one process per host (docs/campaigns.md)";
}

}  // namespace estgraph::framework
