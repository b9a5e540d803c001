# Real sensor data (issue 11): the IMU text reader, RTKLIB time tags, the initial alignment,
# source.ins_gnss_files (compiled in) on tests/data/drive-0708 and walk-0827.
set(INS_GNSS_FILES_DIR ${PROJECT_SOURCE_DIR}/plugins/source/ins_gnss_files)
add_executable(test_imu_text_file test_imu_text_file.cpp)
target_link_libraries(test_imu_text_file PRIVATE estgraph_navigation GTest::gtest_main)
target_compile_definitions(test_imu_text_file PRIVATE ESTGRAPH_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
gtest_discover_tests(test_imu_text_file)

add_executable(test_initial_alignment test_initial_alignment.cpp)
target_link_libraries(test_initial_alignment PRIVATE estgraph_navigation GTest::gtest_main)
gtest_discover_tests(test_initial_alignment)

add_executable(test_ins_gnss_files_source test_ins_gnss_files_source.cpp ${INS_GNSS_FILES_DIR}/ins_gnss_files_source.cpp)
target_include_directories(test_ins_gnss_files_source PRIVATE ${INS_GNSS_FILES_DIR})
target_link_libraries(test_ins_gnss_files_source PRIVATE estgraph_navigation GTest::gtest_main)
target_compile_definitions(test_ins_gnss_files_source PRIVATE ESTGRAPH_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
gtest_discover_tests(test_ins_gnss_files_source DISCOVERY_TIMEOUT 60)

# model.loose_ins_gps (compiled in) on the drive-0708 data set: relinearize() = fresh bind bit
# for bit, the position Jacobian against central differences, outage windows.
set(LOOSE_INS_GPS_DIR ${PROJECT_SOURCE_DIR}/plugins/model/loose_ins_gps)
add_executable(test_loose_ins_gps_model test_loose_ins_gps_model.cpp
  ${LOOSE_INS_GPS_DIR}/loose_ins_gps_model.cpp ${INS_GNSS_FILES_DIR}/ins_gnss_files_source.cpp)
target_include_directories(test_loose_ins_gps_model PRIVATE ${LOOSE_INS_GPS_DIR} ${INS_GNSS_FILES_DIR})
target_link_libraries(test_loose_ins_gps_model PRIVATE estgraph_navigation GTest::gtest_main)
target_compile_definitions(test_loose_ins_gps_model PRIVATE ESTGRAPH_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
gtest_discover_tests(test_loose_ins_gps_model DISCOVERY_TIMEOUT 60)

# source.ins_gnss_rinex (compiled in) on walk-0827: IMU + RINEX pseudoranges in GPST, alignment
# from the single-point solutions; the corrected INS solution of the position sinks.
set(INS_GNSS_RINEX_DIR ${PROJECT_SOURCE_DIR}/plugins/source/ins_gnss_rinex)
add_executable(test_ins_gnss_rinex_source test_ins_gnss_rinex_source.cpp ${INS_GNSS_RINEX_DIR}/ins_gnss_rinex_source.cpp)
target_include_directories(test_ins_gnss_rinex_source PRIVATE ${INS_GNSS_RINEX_DIR})
target_link_libraries(test_ins_gnss_rinex_source PRIVATE estgraph_navigation GTest::gtest_main)
target_compile_definitions(test_ins_gnss_rinex_source PRIVATE ESTGRAPH_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
gtest_discover_tests(test_ins_gnss_rinex_source DISCOVERY_TIMEOUT 60)

# sink.outage_test (compiled in) with model.loose_ins_gps on drive-0708.
set(OUTAGE_TEST_DIR ${PROJECT_SOURCE_DIR}/plugins/sink/outage_test)
add_executable(test_outage_test_sink test_outage_test_sink.cpp ${OUTAGE_TEST_DIR}/outage_test_sink.cpp
  ${LOOSE_INS_GPS_DIR}/loose_ins_gps_model.cpp ${INS_GNSS_FILES_DIR}/ins_gnss_files_source.cpp)
target_include_directories(test_outage_test_sink PRIVATE ${OUTAGE_TEST_DIR} ${LOOSE_INS_GPS_DIR} ${INS_GNSS_FILES_DIR}
  ${PROJECT_SOURCE_DIR}/tests/support)
target_link_libraries(test_outage_test_sink PRIVATE estgraph_navigation GTest::gtest_main)
target_compile_definitions(test_outage_test_sink PRIVATE ESTGRAPH_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
gtest_discover_tests(test_outage_test_sink DISCOVERY_TIMEOUT 60)

# sink.navigation_solution (compiled in) with model.loose_ins_gps on drive-0708.
set(NAVIGATION_SOLUTION_DIR ${PROJECT_SOURCE_DIR}/plugins/sink/navigation_solution)
add_executable(test_navigation_solution_sink test_navigation_solution_sink.cpp
  ${NAVIGATION_SOLUTION_DIR}/navigation_solution_sink.cpp ${LOOSE_INS_GPS_DIR}/loose_ins_gps_model.cpp
  ${INS_GNSS_FILES_DIR}/ins_gnss_files_source.cpp)
target_include_directories(test_navigation_solution_sink PRIVATE ${NAVIGATION_SOLUTION_DIR} ${LOOSE_INS_GPS_DIR}
  ${INS_GNSS_FILES_DIR} ${PROJECT_SOURCE_DIR}/tests/support)
target_link_libraries(test_navigation_solution_sink PRIVATE estgraph_navigation GTest::gtest_main)
target_compile_definitions(test_navigation_solution_sink PRIVATE ESTGRAPH_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
gtest_discover_tests(test_navigation_solution_sink DISCOVERY_TIMEOUT 60)
