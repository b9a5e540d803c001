# model.tight_ins_gps timings on takeoff-510 (issue 5): bind (mechanization + discretisation),
# one UKF pass, one UKF + URTS pass, one EKF pass, the batched measurement function. The model
# is compiled in; the source, filter and smoother plugins are loaded from the build tree
# (tests/tight_ins_gps/takeoff_scenario.hpp).
set(TIGHT_DIR ${PROJECT_SOURCE_DIR}/tests/tight_ins_gps)
add_executable(bench_tight_ins_gps bench_tight_ins_gps.cpp
  ${TIGHT_DIR}/takeoff_scenario.cpp
  ${PROJECT_SOURCE_DIR}/plugins/model/tight_ins_gps/tight_ins_gps_model.cpp)
target_include_directories(bench_tight_ins_gps PRIVATE ${TIGHT_DIR} ${PROJECT_SOURCE_DIR}/plugins/model/tight_ins_gps)
target_link_libraries(bench_tight_ins_gps PRIVATE estgraph_navigation estgraph_framework benchmark::benchmark)
target_compile_definitions(bench_tight_ins_gps PRIVATE
  ESTGRAPH_CONFIG_DIR="${PROJECT_SOURCE_DIR}/configs"
  ESTGRAPH_BUILD_PLUGIN_DIR="${ESTGRAPH_BUILD_PLUGIN_DIR}")
add_dependencies(bench_tight_ins_gps source_ins_gnss_simulator filter_ukf filter_ekf smoother_urts smoother_rts)
