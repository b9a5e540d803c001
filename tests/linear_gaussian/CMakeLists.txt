# Shared estimation math (sdk/estimation) and the linear-Gaussian proof pieces (issue 2).
add_executable(test_estimation_math test_estimation_math.cpp)
target_link_libraries(test_estimation_math PRIVATE estgraph_estimation GTest::gtest_main)
gtest_discover_tests(test_estimation_math)

add_executable(test_chain_statistics test_chain_statistics.cpp)
target_link_libraries(test_chain_statistics PRIVATE estgraph_estimation GTest::gtest_main)
gtest_discover_tests(test_chain_statistics)

# The plugin classes compiled directly into the test (no host needed), checked against the
# independent references in reference_solutions.cpp.
set(LINEAR_GAUSSIAN_PLUGIN_SOURCES
  ${PROJECT_SOURCE_DIR}/plugins/model/linear_gaussian/linear_gaussian_model.cpp
  ${PROJECT_SOURCE_DIR}/plugins/filter/kalman/kalman_filter.cpp
  ${PROJECT_SOURCE_DIR}/plugins/smoother/rts/rts_smoother.cpp
  ${PROJECT_SOURCE_DIR}/plugins/source/model_simulation/model_simulation_source.cpp
  ${PROJECT_SOURCE_DIR}/plugins/sink/estimates_csv/estimates_csv_sink.cpp
  ${PROJECT_SOURCE_DIR}/plugins/sink/summary_metrics/summary_metrics_sink.cpp)
add_library(linear_gaussian_test_support STATIC reference_solutions.cpp ${LINEAR_GAUSSIAN_PLUGIN_SOURCES})
target_link_libraries(linear_gaussian_test_support PUBLIC estgraph_estimation SuiteSparse::CHOLMOD)

add_executable(test_kalman_reference test_kalman_reference.cpp)
target_link_libraries(test_kalman_reference PRIVATE linear_gaussian_test_support GTest::gtest_main)
gtest_discover_tests(test_kalman_reference)

add_executable(test_linear_gaussian_errors test_linear_gaussian_errors.cpp)
target_link_libraries(test_linear_gaussian_errors PRIVATE linear_gaussian_test_support GTest::gtest_main)
gtest_discover_tests(test_linear_gaussian_errors)

add_executable(test_kalman_allocations test_kalman_allocations.cpp)
target_link_libraries(test_kalman_allocations PRIVATE linear_gaussian_test_support GTest::gtest_main)
gtest_discover_tests(test_kalman_allocations)

# estimation::InnovationSensitivity (score, information, one scoring step) against finite
# differences of the Kalman log-likelihood and the stacked Gaussian; EKF and UKF agreement.
add_executable(test_innovation_sensitivity test_innovation_sensitivity.cpp
  ${PROJECT_SOURCE_DIR}/plugins/filter/ekf/extended_kalman_filter.cpp
  ${PROJECT_SOURCE_DIR}/plugins/filter/ukf/unscented_kalman_filter.cpp
  ${PROJECT_SOURCE_DIR}/plugins/filter/ukf/covariance_repair.cpp)
target_link_libraries(test_innovation_sensitivity PRIVATE linear_gaussian_test_support GTest::gtest_main)
gtest_discover_tests(test_innovation_sensitivity)

# estimation::ParameterInformation (CRLB, Jacobi scaling, unobservable directions, step).
add_executable(test_parameter_information test_parameter_information.cpp)
target_link_libraries(test_parameter_information PRIVATE estgraph_estimation GTest::gtest_main)
gtest_discover_tests(test_parameter_information)

add_executable(test_linear_gaussian_sinks test_sinks.cpp)
target_link_libraries(test_linear_gaussian_sinks PRIVATE linear_gaussian_test_support GTest::gtest_main)
gtest_discover_tests(test_linear_gaussian_sinks)

# The same checks through the host, once the framework's experiment runner exists.
if(TARGET estgraph_framework AND EXISTS ${PROJECT_SOURCE_DIR}/framework/include/estgraph/framework/experiment_runner.hpp)
  add_executable(test_linear_gaussian_host test_linear_gaussian_host.cpp)
  target_link_libraries(test_linear_gaussian_host PRIVATE linear_gaussian_test_support
    estgraph_framework yaml-cpp GTest::gtest_main)
  target_compile_definitions(test_linear_gaussian_host PRIVATE
    ESTGRAPH_CONFIG_DIR="${ESTGRAPH_CONFIG_DIR}"
    ESTGRAPH_BUILD_PLUGIN_DIR="${ESTGRAPH_BUILD_PLUGIN_DIR}")
  add_dependencies(test_linear_gaussian_host model_linear_gaussian source_model_simulation
    filter_kalman smoother_rts sink_estimates_csv sink_summary_metrics)
  gtest_discover_tests(test_linear_gaussian_host)
endif()
