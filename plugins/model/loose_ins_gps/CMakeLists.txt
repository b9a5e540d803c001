estgraph_add_plugin(model_loose_ins_gps
  SOURCES loose_ins_gps_model.cpp plugin_entry.cpp
  LINK estgraph_navigation)
