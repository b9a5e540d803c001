# IMU text ingest (issue 11): 100 Hz x 10 minutes must read in <= 0.2 s.
add_executable(bench_real_data bench_real_data.cpp)
target_link_libraries(bench_real_data PRIVATE estgraph_navigation benchmark::benchmark)
target_compile_definitions(bench_real_data PRIVATE ESTGRAPH_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
