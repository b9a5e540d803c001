estgraph_add_plugin(smoother_urts
  SOURCES unscented_rts_smoother.cpp plugin_entry.cpp
  LINK estgraph_estimation)
