#include "estgraph/navigation/trajectory.hpp"

namespace estgraph::navigation {

// Out of line so that the vtable and RTTI live in the navigation library.
Trajectory::~Trajectory() = default;

}  // namespace estgraph::navigation
