#include "ins_gnss_rinex_source.hpp"

ESTGRAPH_PLUGIN(estgraph::plugins::InsGnssRinexSource)
