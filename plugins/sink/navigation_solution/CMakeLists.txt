estgraph_add_plugin(sink_navigation_solution
  SOURCES navigation_solution_sink.cpp plugin_entry.cpp
  LINK estgraph_navigation)
