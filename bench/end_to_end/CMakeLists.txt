# End-to-end cost of `estgraph run` (a child process) against the in-process filter + smoother
# kernel of the same plugin libraries (the build tree's), in one invocation (issue 12).
add_executable(bench_end_to_end bench_end_to_end.cpp)
target_link_libraries(bench_end_to_end PRIVATE estgraph_framework)
target_compile_definitions(bench_end_to_end PRIVATE ESTGRAPH_BUILD_PLUGIN_DIR="${ESTGRAPH_BUILD_PLUGIN_DIR}"
  ESTGRAPH_EXECUTABLE="$<TARGET_FILE:estgraph>")
add_dependencies(bench_end_to_end estgraph)
foreach(plugin source_csv_measurements model_range_bearing filter_ukf smoother_urts sink_summary_metrics
        sink_estimates_csv sink_full_results)
  add_dependencies(bench_end_to_end ${plugin})
endforeach()
