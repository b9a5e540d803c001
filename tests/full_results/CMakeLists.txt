# sink.full_results: its sources compiled into the tests (direct calls) next to the plugin
# libraries of the build tree (host runs). The read-back uses the HDF5 C API only.
set(FULL_RESULTS_DIR ${PROJECT_SOURCE_DIR}/plugins/sink/full_results)
set(FULL_RESULTS_COMMON_SOURCES ${FULL_RESULTS_DIR}/full_results_sink.cpp ${FULL_RESULTS_DIR}/chain_quantities.cpp
    ${FULL_RESULTS_DIR}/buffered_text_file.cpp ${FULL_RESULTS_DIR}/full_results_csv.cpp)

add_executable(test_shortest_decimal test_shortest_decimal.cpp)
target_link_libraries(test_shortest_decimal PRIVATE estgraph_sdk GTest::gtest_main)
gtest_discover_tests(test_shortest_decimal)
# The same test of the portable digit writer (the one built where SSE2 is not available).
add_executable(test_shortest_decimal_scalar test_shortest_decimal.cpp ${PROJECT_SOURCE_DIR}/sdk/core/src/shortest_decimal.cpp)
target_compile_definitions(test_shortest_decimal_scalar PRIVATE ESTGRAPH_SHORTEST_DECIMAL_SCALAR)
target_include_directories(test_shortest_decimal_scalar PRIVATE ${PROJECT_SOURCE_DIR}/sdk/core/include)
target_link_libraries(test_shortest_decimal_scalar PRIVATE fmt::fmt-header-only GTest::gtest_main)
gtest_discover_tests(test_shortest_decimal_scalar)

add_executable(test_buffered_text_file test_buffered_text_file.cpp ${FULL_RESULTS_DIR}/buffered_text_file.cpp)
target_link_libraries(test_buffered_text_file PRIVATE estgraph_sdk GTest::gtest_main)
gtest_discover_tests(test_buffered_text_file)

add_executable(test_full_results_without_hdf5 test_full_results_without_hdf5.cpp ${FULL_RESULTS_COMMON_SOURCES}
  ${FULL_RESULTS_DIR}/full_results_hdf5_unavailable.cpp)
target_link_libraries(test_full_results_without_hdf5 PRIVATE estgraph_sdk GTest::gtest_main)
gtest_discover_tests(test_full_results_without_hdf5)

if(ESTGRAPH_FULL_RESULTS_HDF5 AND TARGET estgraph_framework)
  add_executable(test_full_results test_full_results.cpp hdf5_reader.cpp ${FULL_RESULTS_COMMON_SOURCES}
    ${FULL_RESULTS_DIR}/full_results_hdf5.cpp)
  target_include_directories(test_full_results SYSTEM PRIVATE ${ESTGRAPH_HDF5_INCLUDE_DIRS})
  target_compile_definitions(test_full_results PRIVATE ${ESTGRAPH_HDF5_DEFINITIONS}
    ESTGRAPH_CONFIG_DIR="${ESTGRAPH_CONFIG_DIR}"
    ESTGRAPH_BUILD_PLUGIN_DIR="${ESTGRAPH_BUILD_PLUGIN_DIR}")
  target_link_libraries(test_full_results PRIVATE estgraph_framework ${ESTGRAPH_HDF5_LIBRARIES} GTest::gtest_main)
  add_dependencies(test_full_results sink_full_results model_range_bearing source_model_simulation
    source_csv_measurements filter_ukf smoother_urts)
  gtest_discover_tests(test_full_results)
endif()
