#include "loose_ins_gps_model.hpp"

ESTGRAPH_PLUGIN(estgraph::plugins::LooseInsGpsModel)
