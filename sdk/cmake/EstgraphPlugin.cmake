# estgraph_add_plugin(<target> SOURCES <files...> [LINK <targets...>] [NO_INSTALL])
#
# Builds one estgraph plugin: a shared library exporting its manifest and factory through
# Boost.DLL (see estgraph/plugin.hpp, ESTGRAPH_PLUGIN). Hidden visibility keeps one plugin's
# symbols from shadowing another's; --no-undefined reports missing symbols at link time.
# In the estgraph build tree the library lands in the built-in plugin folder; installed, it
# goes to <prefix>/lib/estgraph/plugins, which the host searches.
function(estgraph_add_plugin target)
  cmake_parse_arguments(ARG "NO_INSTALL" "" "SOURCES;LINK" ${ARGN})
  add_library(${target} MODULE ${ARG_SOURCES})
  if(TARGET estgraph_sdk)
    target_link_libraries(${target} PRIVATE estgraph_sdk ${ARG_LINK})
  else()
    target_link_libraries(${target} PRIVATE estgraph::sdk ${ARG_LINK})
  endif()
  # Installed plugins find the SDK libraries next to the plugin folder (<prefix>/lib), or,
  # built out of tree, where the installed SDK they linked against lives.
  set_target_properties(${target} PROPERTIES
    PREFIX "" OUTPUT_NAME "${target}"
    CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
    INSTALL_RPATH "$ORIGIN/../.." INSTALL_RPATH_USE_LINK_PATH ON)
  if(DEFINED ESTGRAPH_BUILD_PLUGIN_DIR)
    set_target_properties(${target} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${ESTGRAPH_BUILD_PLUGIN_DIR})
    # In the estgraph tree, whose build folder has the install layout (lib/estgraph/plugins):
    # the install RUNPATH from the start, not a ':'-padded one (an empty entry is the current
    # directory to the dynamic loader).
    if(NOT ARG_NO_INSTALL)
      set_target_properties(${target} PROPERTIES BUILD_WITH_INSTALL_RPATH ON)
    endif()
  endif()
  # Not in a clang sanitizer build: clang links the sanitizer runtime into the executable only,
  # so every instrumented library has undefined __asan_*/__ubsan_* symbols until it is loaded.
  if(NOT APPLE AND NOT (ESTGRAPH_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "Clang"))
    target_link_options(${target} PRIVATE -Wl,--no-undefined)
  endif()
  if(NOT ARG_NO_INSTALL)
    install(TARGETS ${target} LIBRARY DESTINATION lib/estgraph/plugins)
  endif()
endfunction()
