estgraph_add_plugin(source_ins_gnss_rinex
  SOURCES ins_gnss_rinex_source.cpp plugin_entry.cpp
  LINK estgraph_navigation)
