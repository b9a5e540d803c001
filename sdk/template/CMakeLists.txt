# A third-party estgraph plugin, built against an installed estgraph SDK.
# Copy this folder, rename the plugin (target, manifest name, class), and build:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<estgraph install prefix>
#   cmake --build build
#   cmake --install build --prefix <where your plugins live>
cmake_minimum_required(VERSION 3.20)
project(estgraph_plugin_template VERSION 1.0.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# estgraph::sdk (and estgraph::estimation; add COMPONENTS navigation for the INS/GNSS library)
# plus the function estgraph_add_plugin().
find_package(estgraph CONFIG REQUIRED)

# The target name is the library file name: <kind>_<name> for a plugin named "<kind>.<name>".
# Installs into <prefix>/lib/estgraph/plugins; point ESTGRAPH_PLUGIN_PATH (or a graph's
# plugin_paths) there.
estgraph_add_plugin(sink_template_counter
  SOURCES src/template_counter_sink.cpp src/plugin_entry.cpp)
estgraph_add_plugin(model_template_ranges
  SOURCES src/template_ranges_model.cpp src/ranges_plugin_entry.cpp)
