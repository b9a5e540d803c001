cmake_minimum_required(VERSION 3.20)
project(estgraph VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ESTGRAPH_BUILD_TESTS "Build the GoogleTest suite" ON)
option(ESTGRAPH_BUILD_BENCHMARKS "Build the Google Benchmark executables" ON)
set(ESTGRAPH_SANITIZE "" CACHE STRING
    "Sanitizers for the whole build (host, libraries, plugins, tests), e.g. address,undefined")

option(ESTGRAPH_FUZZ "Also build the libFuzzer targets of tests/fuzz (clang; implies ESTGRAPH_SANITIZE=address,undefined unless set; scripts/test-sanitizers.sh and scripts/fuzz.sh share such a build folder, build-sanitize/)" OFF)
if(ESTGRAPH_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "ESTGRAPH_FUZZ=ON needs clang (libFuzzer): configure a fresh build folder with CC=clang CXX=clang++")
  endif()
  if(NOT ESTGRAPH_SANITIZE)
    set(ESTGRAPH_SANITIZE address,undefined)
  endif()
endif()
if(ESTGRAPH_SANITIZE)
  # Everything in one build: a plugin and a host that disagree on ASan corrupt each other's heap
  # (PLATFORM.md, "Eigen across the boundary"). Any report fails the test that caused it.
  add_compile_options(-fsanitize=${ESTGRAPH_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all -g1)
  add_link_options(-fsanitize=${ESTGRAPH_SANITIZE})
  add_compile_definitions(ESTGRAPH_SANITIZED_BUILD=1)
endif()

include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/sdk/cmake /usr/share/cmake/geographiclib)

# Everything a plugin built in this tree needs to find at run time before installation.
# The build tree has the install tree's layout (bin/, lib/, lib/estgraph/plugins/), so its programs,
# libraries and plugins are built with their install RUNPATH ($ORIGIN-relative,
# BUILD_WITH_INSTALL_RPATH). Otherwise CMake pads the build tree's RUNPATH with ':' for the
# rewrite at install, and the dynamic loader reads the empty entry as the current directory:
# build/bin/estgraph would look for libstdc++ and libc in whatever folder it is started from.
set(ESTGRAPH_BUILD_PLUGIN_DIR ${CMAKE_BINARY_DIR}/lib/estgraph/plugins)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(GeographicLib REQUIRED)
find_package(CHOLMOD REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
# fast_float (header-only; Debian libfast-float-dev): the number parser of the CSV reader
# (source.csv_measurements). Found on the system, never downloaded.
find_path(ESTGRAPH_FAST_FLOAT_INCLUDE_DIR fast_float/fast_float.h)
if(NOT ESTGRAPH_FAST_FLOAT_INCLUDE_DIR)
  message(FATAL_ERROR "estgraph: fast_float not found (no fast_float/fast_float.h): install libfast-float-dev "
                      "(scripts/install-dependencies.sh), or pass -DESTGRAPH_FAST_FLOAT_INCLUDE_DIR=<folder holding fast_float/>")
endif()
add_library(estgraph_fast_float INTERFACE IMPORTED)
target_include_directories(estgraph_fast_float SYSTEM INTERFACE ${ESTGRAPH_FAST_FLOAT_INCLUDE_DIR})

# xxHash (Debian libxxhash-dev): XXH3-64, the hash of the run journal's files (file_hash.hpp).
# Found on the system, never downloaded.
find_path(ESTGRAPH_XXHASH_INCLUDE_DIR xxhash.h)
find_library(ESTGRAPH_XXHASH_LIBRARY xxhash)
if(NOT ESTGRAPH_XXHASH_INCLUDE_DIR OR NOT ESTGRAPH_XXHASH_LIBRARY)
  message(FATAL_ERROR "estgraph: xxHash not found (xxhash.h and libxxhash): install libxxhash-dev "
                      "(scripts/install-dependencies.sh), or pass -DESTGRAPH_XXHASH_INCLUDE_DIR=<folder holding xxhash.h> "
                      "-DESTGRAPH_XXHASH_LIBRARY=<libxxhash.so>")
endif()
add_library(estgraph_xxhash UNKNOWN IMPORTED)
set_target_properties(estgraph_xxhash PROPERTIES
  IMPORTED_LOCATION ${ESTGRAPH_XXHASH_LIBRARY}
  INTERFACE_INCLUDE_DIRECTORIES ${ESTGRAPH_XXHASH_INCLUDE_DIR})
# A libxxhash built with DISPATCH=1 (Debian's, on x86) has entry points that pick SSE2, AVX2 or
# AVX-512 at run time; without them XXH3 runs at the library's baseline (SSE2 on x86-64).
include(CheckCXXSourceCompiles)
set(CMAKE_REQUIRED_INCLUDES ${ESTGRAPH_XXHASH_INCLUDE_DIR})
set(CMAKE_REQUIRED_LIBRARIES ${ESTGRAPH_XXHASH_LIBRARY})
check_cxx_source_compiles("
#include <xxh_x86dispatch.h>
int main() { XXH3_state_t* s = XXH3_createState(); return XXH3_64bits_update_dispatch(s, \"\", 0) == XXH_OK ? 0 : 1; }"
  ESTGRAPH_XXHASH_HAS_X86_DISPATCH)
unset(CMAKE_REQUIRED_INCLUDES)
unset(CMAKE_REQUIRED_LIBRARIES)
if(ESTGRAPH_XXHASH_HAS_X86_DISPATCH)
  set_property(TARGET estgraph_xxhash PROPERTY INTERFACE_COMPILE_DEFINITIONS ESTGRAPH_XXHASH_DISPATCH=1)
endif()

# MPI campaigns across processes and machines (mpirun -n K estgraph run graph.yaml;
# docs/campaigns.md): optional. AUTO uses MPI when found (Debian: libopenmpi-dev openmpi-bin).
set(ESTGRAPH_MPI AUTO CACHE STRING "MPI campaigns (mpirun -n K estgraph run): AUTO (if found), ON (required), OFF")
set_property(CACHE ESTGRAPH_MPI PROPERTY STRINGS AUTO ON OFF)
set(ESTGRAPH_WITH_MPI OFF)
if(NOT ESTGRAPH_MPI STREQUAL "OFF")
  enable_language(C)  # FindMPI test-compiles a C program
  if(ESTGRAPH_MPI STREQUAL "ON")
    find_package(MPI REQUIRED COMPONENTS C)
  else()
    find_package(MPI COMPONENTS C)
  endif()
  if(MPI_C_FOUND)
    set(ESTGRAPH_WITH_MPI ON)
    find_program(ESTGRAPH_MPIEXEC NAMES mpirun mpiexec HINTS ${MPIEXEC_EXECUTABLE})
  endif()
endif()
message(STATUS "estgraph: MPI campaigns ${ESTGRAPH_WITH_MPI} (ESTGRAPH_MPI=${ESTGRAPH_MPI})")

# estgraph's own shared libraries (SDK, estimation, navigation, framework, MPI module) bind their
# calls to their own functions at link time instead of through the dynamic loader, and do not
# export their inline member functions: every estgraph process maps them, so their symbol
# lookups are paid by every `estgraph validate` and `estgraph run` (docs/performance.md, "Fixed
# cost"). Data (vtables, typeinfo, template statics) stays interposable, so the host and the
# plugins still share one copy of each. Plugins are built with hidden visibility already
# (EstgraphPlugin.cmake).
function(estgraph_bind_locally target)
  set_target_properties(${target} PROPERTIES VISIBILITY_INLINES_HIDDEN ON)
  if(NOT APPLE)
    target_compile_options(${target} PRIVATE -fno-semantic-interposition)
    target_link_options(${target} PRIVATE -Wl,-Bsymbolic-functions)
  endif()
endfunction()

add_subdirectory(sdk)
add_subdirectory(framework)
add_subdirectory(plugins)

if(ESTGRAPH_FUZZ)
  # libFuzzer's coverage feedback, only where input is parsed: the SDK core (values, parameters,
  # input files), the framework (graphs, --set, validation) and the readers of the navigation
  # library; the fuzz_<target> executables instrument their own sources. The numerical code
  # stays uninstrumented, since the sanitizer suite runs the tests in this same build and
  # coverage counters in every Eigen loop made it several times slower.
  target_compile_options(estgraph_sdk PRIVATE -fsanitize=fuzzer-no-link)
  target_compile_options(estgraph_framework PRIVATE -fsanitize=fuzzer-no-link)
  get_target_property(ESTGRAPH_NAVIGATION_READERS estgraph_navigation SOURCES)
  list(FILTER ESTGRAPH_NAVIGATION_READERS INCLUDE REGEX "(rinex_[a-z_]+|[a-z_]+_file|gnss_scenario)\\.cpp$")
  set_source_files_properties(${ESTGRAPH_NAVIGATION_READERS} TARGET_DIRECTORY estgraph_navigation
    PROPERTIES COMPILE_OPTIONS -fsanitize=fuzzer-no-link)
endif()

if(ESTGRAPH_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
if(ESTGRAPH_FUZZ AND NOT ESTGRAPH_BUILD_TESTS)
  add_subdirectory(tests/fuzz)  # (with the tests, tests/CMakeLists.txt adds it)
endif()
if(ESTGRAPH_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
