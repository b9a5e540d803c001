# Filters, smoothers and benchmark models of issue 3 (filter.ukf, filter.ekf, smoother.urts,
# model.range_bearing, model.nonstationary_growth, source.csv_measurements). The plugin classes
# are compiled into the tests directly (no host needed) next to model.linear_gaussian,
# filter.kalman and smoother.rts, the exact references.
set(FILTER_TEST_PLUGIN_SOURCES
  ${PROJECT_SOURCE_DIR}/plugins/filter/ukf/unscented_kalman_filter.cpp
  ${PROJECT_SOURCE_DIR}/plugins/filter/ukf/covariance_repair.cpp
  ${PROJECT_SOURCE_DIR}/plugins/filter/ekf/extended_kalman_filter.cpp
  ${PROJECT_SOURCE_DIR}/plugins/smoother/urts/unscented_rts_smoother.cpp
  ${PROJECT_SOURCE_DIR}/plugins/model/range_bearing/range_bearing_model.cpp
  ${PROJECT_SOURCE_DIR}/plugins/model/nonstationary_growth/nonstationary_growth_model.cpp
  ${PROJECT_SOURCE_DIR}/plugins/source/csv_measurements/csv_measurements_source.cpp
  ${PROJECT_SOURCE_DIR}/plugins/source/csv_measurements/csv_line_reader.cpp
  ${PROJECT_SOURCE_DIR}/plugins/source/csv_measurements/side_data_join.cpp
  ${PROJECT_SOURCE_DIR}/plugins/sink/consistency/consistency_sink.cpp
  ${PROJECT_SOURCE_DIR}/plugins/model/linear_gaussian/linear_gaussian_model.cpp
  ${PROJECT_SOURCE_DIR}/plugins/filter/kalman/kalman_filter.cpp
  ${PROJECT_SOURCE_DIR}/plugins/smoother/rts/rts_smoother.cpp)
add_library(filter_test_support STATIC ${FILTER_TEST_PLUGIN_SOURCES})
target_link_libraries(filter_test_support PUBLIC estgraph_estimation estgraph_fast_float)

foreach(name test_sigma_points test_linear_agreement test_range_bearing test_filter_errors test_filter_allocations test_nonstationary_growth
    test_csv_measurements test_csv_streaming test_csv_parallel_read test_csv_number test_csv_side_data test_monte_carlo_consistency test_small_kernels)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE filter_test_support GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    ESTGRAPH_TEST_DATA_DIR="${ESTGRAPH_TEST_DATA_DIR}"
    ESTGRAPH_CONFIG_DIR="${ESTGRAPH_CONFIG_DIR}"
    ESTGRAPH_BUILD_PLUGIN_DIR="${ESTGRAPH_BUILD_PLUGIN_DIR}")
  gtest_discover_tests(${name})
endforeach()

# The configs through the host (framework::run_experiment with the build tree's plugins).
if(TARGET estgraph_framework AND EXISTS ${PROJECT_SOURCE_DIR}/framework/include/estgraph/framework/experiment_runner.hpp)
  add_executable(test_filters_host test_filters_host.cpp)
  target_link_libraries(test_filters_host PRIVATE estgraph_framework estgraph_estimation GTest::gtest_main)
  target_compile_definitions(test_filters_host PRIVATE
    ESTGRAPH_CONFIG_DIR="${ESTGRAPH_CONFIG_DIR}"
    ESTGRAPH_BUILD_PLUGIN_DIR="${ESTGRAPH_BUILD_PLUGIN_DIR}")
  add_dependencies(test_filters_host filter_ukf filter_ekf smoother_urts smoother_rts
    model_range_bearing model_nonstationary_growth source_model_simulation sink_estimates_csv sink_consistency
    sink_summary_metrics source_csv_measurements)
  gtest_discover_tests(test_filters_host)
endif()
