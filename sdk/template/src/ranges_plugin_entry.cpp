// The one line that exports the plugin (manifest, binary handshake, factory) to the host.
#include "template_ranges_model.hpp"

ESTGRAPH_PLUGIN(estgraph_template::TemplateRangesModel)
