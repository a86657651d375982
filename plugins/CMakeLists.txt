# Runtime plugins: one MODULE library per basis or model, a thin QObject factory with its
# JSON metadata. They link only the core's plugin API and land in ${KW_PLUGIN_OUTPUT_DIR}
# (build tree) and ${KW_PLUGIN_INSTALL_DIR} (installed), where the PluginRegistry looks.

# kw_add_plugin(<target> SOURCES <files...> [LIBS <core libs...>] [OUTPUT_DIR <dir>] [NO_INSTALL])
function(kw_add_plugin target)
    cmake_parse_arguments(ARG "NO_INSTALL" "OUTPUT_DIR" "SOURCES;LIBS" ${ARGN})
    qt_add_plugin(${target})
    target_sources(${target} PRIVATE ${ARG_SOURCES})
    target_link_libraries(${target} PRIVATE koopman_plugin kw_warnings ${ARG_LIBS})
    if(NOT ARG_OUTPUT_DIR)
        set(ARG_OUTPUT_DIR "${KW_PLUGIN_OUTPUT_DIR}")
    endif()
    # The plugin finds libkoopman-* in ../lib of both the build tree and the install prefix.
    set_target_properties(${target} PROPERTIES
        LIBRARY_OUTPUT_DIRECTORY "${ARG_OUTPUT_DIR}"
        PREFIX "lib"
        INSTALL_RPATH "$ORIGIN/../..")
    set_property(GLOBAL APPEND PROPERTY KW_PLUGIN_TARGETS ${target})
    if(NOT ARG_NO_INSTALL)
        install(TARGETS ${target} LIBRARY DESTINATION ${KW_PLUGIN_INSTALL_DIR})
    endif()
endfunction()

foreach(kind bases models)
    file(GLOB children LIST_DIRECTORIES true CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${kind}/*")
    foreach(child IN LISTS children)
        if(EXISTS "${child}/CMakeLists.txt")
            add_subdirectory("${child}")
        endif()
    endforeach()
endforeach()
