estgraph_add_plugin(sink_calibration_table
  SOURCES calibration_table_sink.cpp plugin_entry.cpp
  LINK estgraph_estimation estgraph_navigation)
