estgraph_add_plugin(sink_outage_test
  SOURCES outage_test_sink.cpp plugin_entry.cpp
  LINK estgraph_navigation)
