#include "calibration_table_sink.hpp"

ESTGRAPH_PLUGIN(estgraph::plugins::CalibrationTableSink)
