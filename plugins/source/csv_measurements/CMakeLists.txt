estgraph_add_plugin(source_csv_measurements
  SOURCES csv_measurements_source.cpp csv_line_reader.cpp side_data_join.cpp plugin_entry.cpp
  LINK estgraph_fast_float)
