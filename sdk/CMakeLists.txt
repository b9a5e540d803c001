# The public, installable estgraph SDK. Nothing here depends on framework/.
#   estgraph::sdk         plugin interfaces, parameters, errors, data sets, results (core)
#   estgraph::estimation  sigma-point rules, Cholesky and Gaussian helpers shared by filter plugins
#   estgraph::navigation  optional component: Earth model, strapdown INS, GNSS (ephemeris, RINEX)

if(NOT TARGET GeographicLib::GeographicLib)
  add_library(GeographicLib::GeographicLib UNKNOWN IMPORTED)
  set_target_properties(GeographicLib::GeographicLib PROPERTIES
    IMPORTED_LOCATION "${GeographicLib_LIBRARIES}"
    INTERFACE_INCLUDE_DIRECTORIES "${GeographicLib_INCLUDE_DIRS}")
endif()

include(cmake/EstgraphPlugin.cmake)

# ---- core -------------------------------------------------------------------------------
file(GLOB ESTGRAPH_SDK_SOURCES CONFIGURE_DEPENDS core/src/*.cpp)
add_library(estgraph_sdk SHARED ${ESTGRAPH_SDK_SOURCES})
add_library(estgraph::sdk ALIAS estgraph_sdk)
target_include_directories(estgraph_sdk PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/core/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/core/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# fmt (shortest_decimal.cpp) header-only: one shared library fewer to map and relocate in every
# process that loads the SDK, and Dragonbox inlined.
target_link_libraries(estgraph_sdk PUBLIC Eigen3::Eigen Boost::headers PRIVATE fmt::fmt-header-only)
# Host and every plugin must agree on these (PLATFORM.md: Boost.DLL on 1.74).
target_compile_definitions(estgraph_sdk PUBLIC BOOST_DLL_USE_STD_FS)
target_compile_features(estgraph_sdk PUBLIC cxx_std_17)
set_target_properties(estgraph_sdk PROPERTIES OUTPUT_NAME estgraph_sdk
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR} EXPORT_NAME sdk)
configure_file(core/include/estgraph/version.hpp.in
  ${CMAKE_CURRENT_BINARY_DIR}/core/include/estgraph/version.hpp @ONLY)

# ---- estimation -------------------------------------------------------------------------
file(GLOB ESTGRAPH_ESTIMATION_SOURCES CONFIGURE_DEPENDS estimation/src/*.cpp)
add_library(estgraph_estimation SHARED ${ESTGRAPH_ESTIMATION_SOURCES})
add_library(estgraph::estimation ALIAS estgraph_estimation)
target_include_directories(estgraph_estimation PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/estimation/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(estgraph_estimation PUBLIC estgraph_sdk)
set_target_properties(estgraph_estimation PROPERTIES
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR} EXPORT_NAME estimation)

# ---- navigation (optional component) ----------------------------------------------------
file(GLOB ESTGRAPH_NAVIGATION_SOURCES CONFIGURE_DEPENDS navigation/src/*.cpp)
add_library(estgraph_navigation SHARED ${ESTGRAPH_NAVIGATION_SOURCES})
add_library(estgraph::navigation ALIAS estgraph_navigation)
target_include_directories(estgraph_navigation PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/navigation/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(estgraph_navigation PUBLIC estgraph_sdk GeographicLib::GeographicLib)
set_target_properties(estgraph_navigation PROPERTIES
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR} EXPORT_NAME navigation)
# The SDK libraries find each other next to themselves; the build tree's lib/ is their install
# layout, so they get that RUNPATH from the start (no ':'-padded build RUNPATH, whose empty
# entry the dynamic loader reads as the current directory; top-level CMakeLists.txt).
set_target_properties(estgraph_sdk estgraph_estimation estgraph_navigation PROPERTIES INSTALL_RPATH "$ORIGIN")
foreach(library IN ITEMS estgraph_sdk estgraph_estimation estgraph_navigation)
  estgraph_bind_locally(${library})
endforeach()
if(CMAKE_INSTALL_LIBDIR STREQUAL "lib")
  set_target_properties(estgraph_sdk estgraph_estimation estgraph_navigation PROPERTIES BUILD_WITH_INSTALL_RPATH ON)
endif()

# ---- installation: a CMake package for out-of-tree plugins -------------------------------
include(CMakePackageConfigHelpers)
install(TARGETS estgraph_sdk estgraph_estimation estgraph_navigation EXPORT estgraphTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY core/include/ estimation/include/ navigation/include/
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/core/include/estgraph/version.hpp
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/estgraph)
set(ESTGRAPH_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/estgraph)
install(EXPORT estgraphTargets NAMESPACE estgraph:: DESTINATION ${ESTGRAPH_CMAKE_DIR})
configure_package_config_file(cmake/estgraphConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/estgraphConfig.cmake INSTALL_DESTINATION ${ESTGRAPH_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/estgraphConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/estgraphConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/estgraphConfigVersion.cmake
  cmake/EstgraphPlugin.cmake
  DESTINATION ${ESTGRAPH_CMAKE_DIR})
install(DIRECTORY template/ DESTINATION ${CMAKE_INSTALL_DATADIR}/estgraph/plugin-template)

# ---- the same package in the build tree -------------------------------------------------
# find_package(estgraph) against a build that was not installed:
#   cmake -S my-plugin -B build -Destgraph_DIR=<estgraph build dir>
# The targets point at the build tree's libraries and headers (BUILD_INTERFACE above), and the
# plugin runs with the build tree's host (<build>/bin/estgraph --plugin-path ...).
export(EXPORT estgraphTargets NAMESPACE estgraph:: FILE ${PROJECT_BINARY_DIR}/estgraphTargets.cmake)
configure_package_config_file(cmake/estgraphConfig.cmake.in ${PROJECT_BINARY_DIR}/estgraphConfig.cmake
  INSTALL_DESTINATION ${PROJECT_BINARY_DIR} INSTALL_PREFIX ${PROJECT_BINARY_DIR})
configure_file(${CMAKE_CURRENT_BINARY_DIR}/estgraphConfigVersion.cmake
  ${PROJECT_BINARY_DIR}/estgraphConfigVersion.cmake COPYONLY)
configure_file(cmake/EstgraphPlugin.cmake ${PROJECT_BINARY_DIR}/EstgraphPlugin.cmake COPYONLY)
