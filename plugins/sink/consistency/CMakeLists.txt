estgraph_add_plugin(sink_consistency
  SOURCES consistency_sink.cpp plugin_entry.cpp
  LINK estgraph_estimation)
