#include "estgraph/cpu_features.hpp"

namespace estgraph {

bool cpu_supports_avx2() {
#if (defined(__GNUC__) || defined(__clang__)) && (defined(__x86_64__) || defined(__i386__))
  static const bool has = [] {
    __builtin_cpu_init();  // in case this runs before libgcc's own initialisation (static constructors)
    return __builtin_cpu_supports("avx2") != 0;
  }();
  return has;
#else
  return false;
#endif
}

}  // namespace estgraph
