#include "ins_gnss_files_source.hpp"

ESTGRAPH_PLUGIN(estgraph::plugins::InsGnssFilesSource)
