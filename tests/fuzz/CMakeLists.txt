# Fuzz targets of the parsers (one fuzz_<target>.cpp each, defining LLVMFuzzerTestOneInput).
#
#  - With the tests (every build folder but a fuzz-only one), each one is linked with
#    replay_main.cpp into fuzz_replay_<target> and the test fuzz.replay.<target> runs it on the
#    committed seed corpus (corpus/<target>/) and on every input a fuzzer once failed on
#    (tests/data/fuzz-regressions/<target>/).
#  - With -DESTGRAPH_FUZZ=ON (clang; everything built with address + undefined sanitizers, the
#    parsers with coverage instrumentation, see CMakeLists.txt and scripts/fuzz.sh) each one is
#    also a libFuzzer executable fuzz_<target>. The sanitizer suite's folder build-sanitize/ is such a build: one
#    instrumented build serves the sanitizer suite and the fuzzers.
set(FUZZ_TARGETS graph set rinex_observation rinex_navigation rtklib_pos csv_measurements scenario matrix_text_file
    elf_exports)
set(FUZZ_REGRESSIONS ${PROJECT_SOURCE_DIR}/tests/data/fuzz-regressions)

# The graph and --set targets validate against the framework tests' toy plugins; a fuzz-only
# build folder (no tests) builds its own copies, as <source file>:<library file name> (the host
# finds a plugin by its file name: source_toy_random holds source.toy_random).
set(FUZZ_TOY_PLUGINS toy_random_source:source_toy_random toy_random_walk_model:model_toy_random_walk
    toy_kalman_filter:filter_toy_kalman toy_drift_learner:learner_toy_drift toy_csv_sink:sink_toy_csv)
if(ESTGRAPH_BUILD_TESTS)
  set(FUZZ_PLUGIN_DIR ${CMAKE_BINARY_DIR}/test-plugins/good)
  set(FUZZ_PLUGIN_TARGETS estgraph_framework_test_plugins)
else()
  set(FUZZ_PLUGIN_DIR ${CMAKE_BINARY_DIR}/fuzz-plugins)
  set(FUZZ_PLUGIN_TARGETS)
  foreach(entry IN LISTS FUZZ_TOY_PLUGINS)
    string(REPLACE ":" ";" entry ${entry})
    list(GET entry 0 plugin)
    list(GET entry 1 library_name)
    estgraph_add_plugin(fuzz_${plugin} SOURCES ${PROJECT_SOURCE_DIR}/tests/framework/plugins/${plugin}.cpp NO_INSTALL)
    set_target_properties(fuzz_${plugin} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${FUZZ_PLUGIN_DIR}
                          OUTPUT_NAME ${library_name})
    list(APPEND FUZZ_PLUGIN_TARGETS fuzz_${plugin})
  endforeach()
endif()

# The harness `name` linked into `target` with what it reads.
function(estgraph_fuzz_link target name)
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  if(name STREQUAL "graph" OR name STREQUAL "set")
    target_link_libraries(${target} PRIVATE estgraph_framework)
    target_compile_definitions(${target} PRIVATE ESTGRAPH_FUZZ_PLUGIN_DIR="${FUZZ_PLUGIN_DIR}")
    add_dependencies(${target} ${FUZZ_PLUGIN_TARGETS})
  elseif(name STREQUAL "matrix_text_file" OR name STREQUAL "elf_exports")
    target_link_libraries(${target} PRIVATE estgraph_framework)
  elseif(name STREQUAL "csv_measurements")
    target_sources(${target} PRIVATE ${PROJECT_SOURCE_DIR}/plugins/source/csv_measurements/csv_measurements_source.cpp
                                     ${PROJECT_SOURCE_DIR}/plugins/source/csv_measurements/csv_line_reader.cpp
                                     ${PROJECT_SOURCE_DIR}/plugins/source/csv_measurements/side_data_join.cpp)
    target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/plugins/source/csv_measurements)
    target_link_libraries(${target} PRIVATE estgraph_sdk estgraph_fast_float)
  elseif(name STREQUAL "scenario")
    target_sources(${target} PRIVATE ${PROJECT_SOURCE_DIR}/plugins/source/ins_gnss_simulator/scenario_file.cpp)
    target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/plugins/source/ins_gnss_simulator)
    target_link_libraries(${target} PRIVATE estgraph_navigation yaml-cpp)
  else()
    target_link_libraries(${target} PRIVATE estgraph_navigation)
  endif()
endfunction()

function(estgraph_fuzz_target name)
  if(ESTGRAPH_BUILD_TESTS)
    add_executable(fuzz_replay_${name} fuzz_${name}.cpp replay_main.cpp)
    estgraph_fuzz_link(fuzz_replay_${name} ${name})
    add_test(NAME fuzz.replay.${name}
      COMMAND fuzz_replay_${name} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name} ${FUZZ_REGRESSIONS}/${name})
    set_tests_properties(fuzz.replay.${name} PROPERTIES LABELS fuzz TIMEOUT 120)
  endif()
  if(ESTGRAPH_FUZZ)
    add_executable(fuzz_${name} fuzz_${name}.cpp)
    target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    estgraph_fuzz_link(fuzz_${name} ${name})
  endif()
endfunction()

foreach(name IN LISTS FUZZ_TARGETS)
  estgraph_fuzz_target(${name})
endforeach()
if(ESTGRAPH_FUZZ)
  add_custom_target(estgraph_fuzz_targets)
  foreach(name IN LISTS FUZZ_TARGETS)
    add_dependencies(estgraph_fuzz_targets fuzz_${name})
  endforeach()
endif()
