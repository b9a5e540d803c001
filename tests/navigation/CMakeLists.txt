# Navigation library (sdk/navigation: Earth model, strapdown INS, trajectory and IMU simulator)
# and its plugins source.ins_gnss_simulator and sink.open_loop_ins (issue 4).
set(NAVIGATION_PLUGIN_SOURCES
  ${PROJECT_SOURCE_DIR}/plugins/source/ins_gnss_simulator/scenario_file.cpp
  ${PROJECT_SOURCE_DIR}/plugins/source/ins_gnss_simulator/ins_gnss_simulator_source.cpp
  ${PROJECT_SOURCE_DIR}/plugins/sink/open_loop_ins/open_loop_ins_sink.cpp)
add_library(navigation_test_support STATIC navigation_test_support.cpp ${NAVIGATION_PLUGIN_SOURCES})
target_include_directories(navigation_test_support PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}
  ${PROJECT_SOURCE_DIR}/plugins/source/ins_gnss_simulator
  ${PROJECT_SOURCE_DIR}/plugins/sink/open_loop_ins)
target_link_libraries(navigation_test_support PUBLIC estgraph_navigation yaml-cpp GTest::gtest)
target_compile_definitions(navigation_test_support PUBLIC
  ESTGRAPH_CONFIG_DIR="${ESTGRAPH_CONFIG_DIR}"
  ESTGRAPH_BUILD_PLUGIN_DIR="${ESTGRAPH_BUILD_PLUGIN_DIR}")

foreach(name test_earth_model test_rotation test_trajectory_imu test_sampled_trajectory test_imu_error_model
             test_strapdown_mechanization test_ins_plugins)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE navigation_test_support GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30)
endforeach()

# test_ins_plugins also runs configs/examples/open_loop_ins.yaml through the host when the
# framework is part of the build.
if(TARGET estgraph_framework AND EXISTS ${PROJECT_SOURCE_DIR}/framework/include/estgraph/framework/experiment_runner.hpp)
  target_link_libraries(test_ins_plugins PRIVATE estgraph_framework)
  target_compile_definitions(test_ins_plugins PRIVATE ESTGRAPH_HAVE_FRAMEWORK=1)
  add_dependencies(test_ins_plugins source_ins_gnss_simulator sink_open_loop_ins)
endif()

# The same example through the command line: `estgraph run` must write the error CSV.
if(TARGET estgraph)
  set(NAVIGATION_CLI_OUT ${CMAKE_CURRENT_BINARY_DIR}/open_loop_ins_cli)
  add_test(NAME navigation.open_loop_ins_cli
    COMMAND sh -c "rm -rf '${NAVIGATION_CLI_OUT}' && '$<TARGET_FILE:estgraph>' run '${ESTGRAPH_CONFIG_DIR}/examples/open_loop_ins.yaml' --out '${NAVIGATION_CLI_OUT}' --set ins.figure=false && test -s '${NAVIGATION_CLI_OUT}/runs/run-0000/open_loop_ins_error.csv' && grep -q final_horizontal_error_m '${NAVIGATION_CLI_OUT}/metrics.csv'")
endif()

# Sensors along a recorded path: configs/examples/trajectory_from_file.yaml through the command
# line; the error-free IMU mechanized must return the path (final horizontal error < 1 mm).
if(TARGET estgraph)
  set(NAVIGATION_RECORDED_OUT ${CMAKE_CURRENT_BINARY_DIR}/trajectory_from_file_cli)
  add_test(NAME navigation.trajectory_from_file_cli
    COMMAND sh -c "rm -rf '${NAVIGATION_RECORDED_OUT}' && '$<TARGET_FILE:estgraph>' run '${ESTGRAPH_CONFIG_DIR}/examples/trajectory_from_file.yaml' --out '${NAVIGATION_RECORDED_OUT}' --set ins.figure=false --set ins.series=imu.true && test -s '${NAVIGATION_RECORDED_OUT}/runs/run-0000/open_loop_ins_error.csv' && awk -F, 'NR == 2 { exit !($3 < 1e-3) }' '${NAVIGATION_RECORDED_OUT}/metrics.csv'")
endif()
