# estgraph::write_shortest_decimal against std::to_chars on the numbers the CSV sinks write.
add_executable(bench_shortest_decimal bench_shortest_decimal.cpp)
target_link_libraries(bench_shortest_decimal PRIVATE estgraph_sdk benchmark::benchmark)
