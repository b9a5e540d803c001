# The tight INS/GPS error-state model (issue 5): library pieces in sdk/navigation and the
# plugin model.tight_ins_gps.
add_executable(test_ins_error_model test_ins_error_model.cpp)
target_link_libraries(test_ins_error_model PRIVATE estgraph_navigation GTest::gtest_main)
gtest_discover_tests(test_ins_error_model)

# Scenario data sets as the host makes them: source.ins_gnss_simulator and the filter/smoother
# plugins are loaded from the build tree through the framework's registry; the GNSS section
# (navigation::GnssScenarioSimulator) and model.tight_ins_gps are compiled in.
add_library(tight_ins_gps_test_support STATIC takeoff_scenario.cpp consistency_campaign.cpp
  ${PROJECT_SOURCE_DIR}/plugins/model/tight_ins_gps/tight_ins_gps_model.cpp)
target_include_directories(tight_ins_gps_test_support PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/plugins/model/tight_ins_gps)
target_link_libraries(tight_ins_gps_test_support PUBLIC estgraph_navigation estgraph_estimation estgraph_framework)
target_compile_definitions(tight_ins_gps_test_support PUBLIC
  ESTGRAPH_CONFIG_DIR="${ESTGRAPH_CONFIG_DIR}"
  ESTGRAPH_BUILD_PLUGIN_DIR="${ESTGRAPH_BUILD_PLUGIN_DIR}")
add_dependencies(tight_ins_gps_test_support source_ins_gnss_simulator filter_ukf filter_ekf smoother_urts)

add_executable(test_gnss_scenario test_gnss_scenario.cpp)
target_link_libraries(test_gnss_scenario PRIVATE tight_ins_gps_test_support yaml-cpp GTest::gtest_main)
target_include_directories(test_gnss_scenario PRIVATE ${PROJECT_SOURCE_DIR}/plugins/source/ins_gnss_simulator)
gtest_discover_tests(test_gnss_scenario)

add_executable(test_tight_ins_gps_model test_tight_ins_gps_model.cpp)
target_link_libraries(test_tight_ins_gps_model PRIVATE tight_ins_gps_test_support GTest::gtest_main)
gtest_discover_tests(test_tight_ins_gps_model DISCOVERY_TIMEOUT 60)

# Relinearization: relinearize(Θ_ref) = a fresh bind at Θ_ref, bit for bit; no allocation
# after the first call (malloc is interposed in this executable).
add_executable(test_tight_ins_gps_relinearization test_tight_ins_gps_relinearization.cpp)
target_link_libraries(test_tight_ins_gps_relinearization PRIVATE tight_ins_gps_test_support GTest::gtest_main)
gtest_discover_tests(test_tight_ins_gps_relinearization DISCOVERY_TIMEOUT 60)

# The fast paths of sdk/navigation that relinearisation relies on (gravity grid, mechanization,
# backward discretisation, AVX2 loops) against the direct computations.
add_executable(test_navigation_kernels test_navigation_kernels.cpp)
target_link_libraries(test_navigation_kernels PRIVATE tight_ins_gps_test_support GTest::gtest_main)
gtest_discover_tests(test_navigation_kernels DISCOVERY_TIMEOUT 60)

# source.ins_gnss_simulator's process-wide cache of the deterministic part of a scenario (the
# plugin's classes compiled in, so that the test sees the cache the source uses).
set(INS_GNSS_SIMULATOR_DIR ${PROJECT_SOURCE_DIR}/plugins/source/ins_gnss_simulator)
add_executable(test_ins_gnss_simulator_cache test_ins_gnss_simulator_cache.cpp
  ${INS_GNSS_SIMULATOR_DIR}/ins_gnss_simulator_source.cpp ${INS_GNSS_SIMULATOR_DIR}/scenario_file.cpp)
target_include_directories(test_ins_gnss_simulator_cache PRIVATE ${INS_GNSS_SIMULATOR_DIR})
target_link_libraries(test_ins_gnss_simulator_cache PRIVATE tight_ins_gps_test_support yaml-cpp GTest::gtest_main)
gtest_discover_tests(test_ins_gnss_simulator_cache DISCOVERY_TIMEOUT 60)

# A scenario date its navigation file does not cover: error, warning (the plugin's classes
# compiled in).
add_executable(test_scenario_ephemeris_coverage test_scenario_ephemeris_coverage.cpp
  ${INS_GNSS_SIMULATOR_DIR}/ins_gnss_simulator_source.cpp ${INS_GNSS_SIMULATOR_DIR}/scenario_file.cpp)
target_include_directories(test_scenario_ephemeris_coverage PRIVATE ${INS_GNSS_SIMULATOR_DIR})
target_link_libraries(test_scenario_ephemeris_coverage PRIVATE tight_ins_gps_test_support yaml-cpp GTest::gtest_main)
target_compile_definitions(test_scenario_ephemeris_coverage PRIVATE ESTGRAPH_TEST_DATA_DIR="${ESTGRAPH_TEST_DATA_DIR}")
gtest_discover_tests(test_scenario_ephemeris_coverage)

# (c) UKF + URTS Monte Carlo consistency: 10 runs in the default suite, 50 runs labelled long.
add_executable(test_tight_ukf_consistency test_tight_ukf_consistency.cpp)
target_link_libraries(test_tight_ukf_consistency PRIVATE tight_ins_gps_test_support GTest::gtest_main)
target_compile_definitions(test_tight_ukf_consistency PRIVATE TIGHT_INS_GPS_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}")
gtest_discover_tests(test_tight_ukf_consistency DISCOVERY_TIMEOUT 60
  TEST_FILTER "TightUkfConsistency.*" PROPERTIES TIMEOUT 600)
gtest_discover_tests(test_tight_ukf_consistency DISCOVERY_TIMEOUT 60
  TEST_FILTER "TightUkfConsistencyLong.*" PROPERTIES LABELS long TIMEOUT 1800)

# (c) through the host (framework run_experiment on configs/examples/tight_ukf_true_bias.yaml).
add_executable(test_tight_ukf_host test_tight_ukf_host.cpp)
target_link_libraries(test_tight_ukf_host PRIVATE tight_ins_gps_test_support GTest::gtest_main)
target_compile_definitions(test_tight_ukf_host PRIVATE TIGHT_INS_GPS_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}")
add_dependencies(test_tight_ukf_host model_tight_ins_gps sink_estimates_csv sink_summary_metrics)
gtest_discover_tests(test_tight_ukf_host DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
