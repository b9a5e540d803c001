#include "navigation_solution_sink.hpp"

ESTGRAPH_PLUGIN(estgraph::plugins::NavigationSolutionSink)
