# The application layer: composes core, the plugin registry, jobs, reports, serial
# acquisition, the CLI and the GUI. Each folder is a static library of its own (tested
# directly by tests/app and tests/gui); the executables are thin mains.
set(KW_APP_DIR "${CMAKE_CURRENT_SOURCE_DIR}")

configure_file(BuildInfo.h.in "${CMAKE_CURRENT_BINARY_DIR}/generated/koopman/BuildInfo.h" @ONLY)
add_library(koopman_buildinfo INTERFACE)
target_include_directories(koopman_buildinfo INTERFACE "${CMAKE_CURRENT_BINARY_DIR}/generated")

# kw_app_library(<name> <dir> LIBS <libs...>): a static library from app/<dir>/*.cpp.
function(kw_app_library name dir)
    cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
    file(GLOB sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp"
                                        "${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*/*.cpp"
                                        "${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.h"
                                        "${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*/*.h")
    add_library(${name} STATIC ${sources})
    target_include_directories(${name} PUBLIC "${KW_APP_DIR}")
    target_link_libraries(${name} PUBLIC ${ARG_LIBS} PRIVATE kw_warnings)
endfunction()

kw_app_library(koopman_registry registry LIBS koopman_core koopman_plugin Qt6::Core)
target_compile_definitions(koopman_registry PRIVATE
    KW_BUILD_PLUGIN_DIR="${KW_PLUGIN_OUTPUT_DIR}"
    KW_INSTALL_PLUGIN_SUBDIR="${KW_PLUGIN_INSTALL_DIR}")

foreach(part jobs report serial)
    if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt")
        add_subdirectory(${part})
    endif()
endforeach()

add_subdirectory(cli)
if(KW_BUILD_GUI AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/gui/CMakeLists.txt")
    add_subdirectory(gui)
endif()
