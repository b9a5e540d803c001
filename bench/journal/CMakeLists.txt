# The run journal's file hashes (framework/include/estgraph/framework/file_hash.hpp) on files in
# the page cache: XXH3-64 against FNV-1a 64, the hash of the journals before it.
add_executable(bench_file_hash bench_file_hash.cpp)
target_link_libraries(bench_file_hash PRIVATE estgraph_framework benchmark::benchmark)
