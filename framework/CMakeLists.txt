# Host runtime: plugin loading, graph building and validation, experiment runner, outputs, CLI.
find_package(Threads REQUIRED)
file(GLOB ESTGRAPH_FRAMEWORK_SOURCES CONFIGURE_DEPENDS src/*.cpp)
add_library(estgraph_framework SHARED ${ESTGRAPH_FRAMEWORK_SOURCES})
add_library(estgraph::framework ALIAS estgraph_framework)
target_include_directories(estgraph_framework PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(estgraph_framework PUBLIC estgraph_sdk PRIVATE yaml-cpp estgraph_xxhash Threads::Threads)
estgraph_bind_locally(estgraph_framework)
target_link_libraries(estgraph_framework PRIVATE ${CMAKE_DL_LIBS})
# The MPI campaign (mpi_campaign.hpp) is a module loaded only in an MPI job
# (src/mpi_campaign_loader.cpp), so that no other estgraph process maps libmpi at start.
if(ESTGRAPH_WITH_MPI)
  add_library(estgraph_mpi MODULE mpi/mpi_campaign.cpp)
  target_link_libraries(estgraph_mpi PRIVATE estgraph_framework MPI::MPI_C)
  estgraph_bind_locally(estgraph_mpi)
  set_target_properties(estgraph_mpi PROPERTIES
    CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON INSTALL_RPATH "$ORIGIN")
  if(CMAKE_INSTALL_LIBDIR STREQUAL "lib")
    set_target_properties(estgraph_mpi PROPERTIES BUILD_WITH_INSTALL_RPATH ON)
  endif()
  target_compile_definitions(estgraph_framework PRIVATE ESTGRAPH_MPI_MODULE="libestgraph_mpi.so")
  install(TARGETS estgraph_mpi LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
endif()
target_compile_definitions(estgraph_framework PRIVATE
  ESTGRAPH_BUILD_PLUGIN_DIR="${ESTGRAPH_BUILD_PLUGIN_DIR}"
  ESTGRAPH_BUILD_BINARY_DIR="${CMAKE_BINARY_DIR}")
set_target_properties(estgraph_framework PROPERTIES
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
  INSTALL_RPATH "$ORIGIN")

add_executable(estgraph cli/main.cpp)
target_link_libraries(estgraph PRIVATE estgraph_framework CLI11::CLI11)
set_target_properties(estgraph PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin
  INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
if(ESTGRAPH_WITH_MPI)
  add_dependencies(estgraph estgraph_mpi)  # loaded in an MPI job
endif()

if(CMAKE_INSTALL_LIBDIR STREQUAL "lib")  # the build tree's layout (top-level CMakeLists.txt)
  set_target_properties(estgraph_framework estgraph PROPERTIES BUILD_WITH_INSTALL_RPATH ON)
endif()

install(TARGETS estgraph_framework
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS estgraph RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
