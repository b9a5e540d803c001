# Tests of the host runtime (framework/): unit tests, runner integration tests, CLI tests that
# drive the real `estgraph` executable on bad inputs, and the out-of-tree SDK test.

# ---- test-only plugins: built into their own folders, never installed ---------------------
set(ESTGRAPH_TEST_PLUGIN_DIR ${CMAKE_BINARY_DIR}/test-plugins)
set(ESTGRAPH_FRAMEWORK_TEST_PLUGINS)
function(estgraph_framework_test_plugin target folder source)
  estgraph_add_plugin(${target} SOURCES plugins/${source} NO_INSTALL)
  set_target_properties(${target} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${ESTGRAPH_TEST_PLUGIN_DIR}/${folder})
  set(ESTGRAPH_FRAMEWORK_TEST_PLUGINS ${ESTGRAPH_FRAMEWORK_TEST_PLUGINS} ${target} PARENT_SCOPE)
endfunction()
estgraph_framework_test_plugin(source_toy_random good toy_random_source.cpp)
estgraph_framework_test_plugin(model_toy_random_walk good toy_random_walk_model.cpp)
estgraph_framework_test_plugin(filter_toy_kalman good toy_kalman_filter.cpp)
estgraph_framework_test_plugin(learner_toy_drift good toy_drift_learner.cpp)
estgraph_framework_test_plugin(sink_toy_csv good toy_csv_sink.cpp)
estgraph_framework_test_plugin(filter_throwing good throwing_filter.cpp)
estgraph_framework_test_plugin(filter_wrong_kind good wrong_kind_filter.cpp)
estgraph_framework_test_plugin(filter_phased_work good phased_work_filter.cpp)
# Incompatible binaries, each alone in its folder.
estgraph_framework_test_plugin(filter_bad_abi bad-abi handshake_probe_filter.cpp)
target_compile_definitions(filter_bad_abi PRIVATE ESTGRAPH_PLUGIN_ABI_VERSION=999 PROBE_NAME="filter.bad_abi")
estgraph_framework_test_plugin(filter_bad_align bad-align handshake_probe_filter.cpp)
target_compile_definitions(filter_bad_align PRIVATE EIGEN_MAX_ALIGN_BYTES=64 PROBE_NAME="filter.bad_align")
estgraph_framework_test_plugin(filter_bad_simd bad-simd handshake_probe_filter.cpp)
target_compile_definitions(filter_bad_simd PRIVATE EIGEN_DONT_VECTORIZE EIGEN_MAX_ALIGN_BYTES=16 PROBE_NAME="filter.bad_simd")
# A shared library that is not a plugin, next to the good ones: discovery must skip it.
add_library(not_a_plugin SHARED plugins/not_a_plugin.cpp)
set_target_properties(not_a_plugin PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${ESTGRAPH_TEST_PLUGIN_DIR}/good)
list(APPEND ESTGRAPH_FRAMEWORK_TEST_PLUGINS not_a_plugin)
add_custom_target(estgraph_framework_test_plugins DEPENDS ${ESTGRAPH_FRAMEWORK_TEST_PLUGINS})

set(ESTGRAPH_FRAMEWORK_TEST_DEFINITIONS
  ESTGRAPH_TEST_PLUGIN_DIR="${ESTGRAPH_TEST_PLUGIN_DIR}"
  ESTGRAPH_FRAMEWORK_GRAPHS="${CMAKE_CURRENT_SOURCE_DIR}/graphs"
  ESTGRAPH_CONFIG_DIR="${ESTGRAPH_CONFIG_DIR}"
  ESTGRAPH_BUILD_PLUGIN_DIR="${ESTGRAPH_BUILD_PLUGIN_DIR}"
  ESTGRAPH_EXECUTABLE="$<TARGET_FILE:estgraph>"
  ESTGRAPH_TEST_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/work")

function(estgraph_framework_test target)
  add_executable(${target} ${ARGN})
  target_link_libraries(${target} PRIVATE estgraph_framework GTest::gtest_main)
  target_compile_definitions(${target} PRIVATE ${ESTGRAPH_FRAMEWORK_TEST_DEFINITIONS})
  add_dependencies(${target} estgraph_framework_test_plugins estgraph)
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS framework)
endfunction()

estgraph_framework_test(test_framework_units units_test.cpp)
estgraph_framework_test(test_framework_yaml_writer yaml_writer_test.cpp)
target_link_libraries(test_framework_yaml_writer PRIVATE yaml-cpp)
estgraph_framework_test(test_framework_plugins plugin_loading_test.cpp)
estgraph_framework_test(test_framework_runner runner_test.cpp)
estgraph_framework_test(test_framework_isolated_run isolated_run_test.cpp)
estgraph_framework_test(test_framework_cli cli_test.cpp)
estgraph_framework_test(test_framework_profile profile_test.cpp)
estgraph_framework_test(test_framework_results_folder results_folder_safety_test.cpp)
# kill -9 and --resume of campaigns on the real executable (docs/campaigns.md).
estgraph_framework_test(test_framework_resume resume_test.cpp)
# The journal's file hashes: XXH3-64 against xxhsum's values, FNV-1a 64 against its definition.
estgraph_framework_test(test_framework_file_hash file_hash_test.cpp)
estgraph_framework_test(test_framework_input_limits input_limits_test.cpp)
# MPI campaigns: the mpirun tests skip in a build without MPI (ESTGRAPH_MPI).
estgraph_framework_test(test_framework_mpi mpi_test.cpp)
target_compile_definitions(test_framework_mpi PRIVATE
  ESTGRAPH_TEST_MPIEXEC="$<$<BOOL:${ESTGRAPH_WITH_MPI}>:${ESTGRAPH_MPIEXEC}>")
# Input files named by a graph, on the shipped readers (built-in plugin folder of the build tree).
estgraph_framework_test(test_framework_input_files input_files_test.cpp)
target_compile_definitions(test_framework_input_files PRIVATE ESTGRAPH_TEST_DATA_DIR="${ESTGRAPH_TEST_DATA_DIR}")
foreach(plugin source_csv_measurements source_gnss_rinex source_ins_gnss_simulator)
  if(TARGET ${plugin})
    add_dependencies(test_framework_input_files ${plugin})
  endif()
endforeach()
# The CLI test also runs configs/examples/linear_gaussian.yaml on the shipped plugins, and
# validates graphs naming missing input files (source.csv_measurements).
foreach(plugin model_linear_gaussian source_model_simulation filter_kalman smoother_rts sink_estimates_csv
        sink_summary_metrics source_csv_measurements)
  if(TARGET ${plugin})
    add_dependencies(test_framework_cli ${plugin})
  endif()
endforeach()

# No empty RUNPATH entry (the current directory) in the build tree's programs and libraries.
add_test(NAME framework.runpath_has_no_current_directory
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/runpath_check.sh ${CMAKE_BINARY_DIR}/bin ${CMAKE_BINARY_DIR}/lib
          ${ESTGRAPH_BUILD_PLUGIN_DIR})
set_tests_properties(framework.runpath_has_no_current_directory PROPERTIES LABELS framework)

# estgraph's libraries bind their own functions locally; no libfmt (docs/performance.md).
if(NOT APPLE)
  add_test(NAME framework.libraries_bind_their_own_functions
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/local_binding_check.sh ${CMAKE_BINARY_DIR})
  set_tests_properties(framework.libraries_bind_their_own_functions PROPERTIES LABELS framework)
endif()

# MPI is a module loaded only by MPI ranks (mpi_campaign.hpp): not linked into estgraph.
if(ESTGRAPH_WITH_MPI)
  add_test(NAME framework.mpi_module_loaded_only_by_mpi_ranks
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mpi_module_check.sh ${CMAKE_BINARY_DIR})
  set_tests_properties(framework.mpi_module_loaded_only_by_mpi_ranks PROPERTIES LABELS framework)
endif()

# ---- a plugin built out of tree against the installed SDK --------------------------------
add_test(NAME framework.out_of_tree_sdk
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/out_of_tree_sdk.sh ${CMAKE_BINARY_DIR} ${CMAKE_COMMAND})
set_tests_properties(framework.out_of_tree_sdk PROPERTIES LABELS framework TIMEOUT 300)

# Peak memory of a whole `estgraph run` per epoch (issue 12), on the shipped plugins.
estgraph_framework_test(test_end_to_end_memory end_to_end_memory_test.cpp)
foreach(plugin source_csv_measurements model_range_bearing filter_ukf smoother_urts sink_summary_metrics)
  add_dependencies(test_end_to_end_memory ${plugin})
endforeach()
# The SDK's contiguous per-epoch result storage.
estgraph_framework_test(test_epoch_array epoch_array_test.cpp)
# The host's heap policy (huge pages, no trimming), in process.
estgraph_framework_test(test_run_heap run_heap_test.cpp)
# First touch of large result blocks on an idle core (MADV_POPULATE_WRITE), in process.
estgraph_framework_test(test_first_touch_ahead first_touch_ahead_test.cpp)
