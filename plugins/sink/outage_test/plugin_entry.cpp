#include "outage_test_sink.hpp"

ESTGRAPH_PLUGIN(estgraph::plugins::OutageTestSink)
