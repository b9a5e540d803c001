#include "consistency_sink.hpp"

ESTGRAPH_PLUGIN(estgraph::plugins::ConsistencySink)
