#pragma once
/// \file usable_cpus.hpp
/// The CPUs this process may run on (its affinity mask, e.g. under `taskset` or a container's
/// cpuset), at least 1. std::thread::hardware_concurrency() counts the machine's online CPUs
/// instead, which can be more.

namespace estgraph::framework {

int usable_cpus();

}  // namespace estgraph::framework
