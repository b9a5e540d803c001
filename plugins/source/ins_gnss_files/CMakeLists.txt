estgraph_add_plugin(source_ins_gnss_files
  SOURCES ins_gnss_files_source.cpp plugin_entry.cpp
  LINK estgraph_navigation)
