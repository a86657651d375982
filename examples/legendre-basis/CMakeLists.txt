# An out-of-tree basis plugin for Koopman Workbench: Legendre polynomials (docs/plugins.md).
# Built against the installed SDK only (the koopman-workbench-dev package, or any prefix the
# workbench was installed into):
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/usr && cmake --build build
#   KOOPMAN_PLUGIN_PATH=$PWD/build koopman-cli fit SESSION --model linear --basis legendre --degree 3
cmake_minimum_required(VERSION 3.16)
project(legendre_basis VERSION 1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
    set(CMAKE_BUILD_TYPE Release)
endif()

# The SDK brings what its headers need: Qt Core (for qt_add_plugin and the interface IID),
# Eigen and nlohmann-json.
find_package(KoopmanWorkbench 0.1 REQUIRED)
find_package(Qt6 REQUIRED COMPONENTS Core)

# legendre.json states the plugin API this code was written for ("apiVersion"); the workbench
# skips a plugin whose version is not its own, so refuse to build against another one.
set(LEGENDRE_PLUGIN_API_VERSION 2)
if(NOT KoopmanWorkbench_PLUGIN_API_VERSION EQUAL LEGENDRE_PLUGIN_API_VERSION)
    message(FATAL_ERROR "legendre-basis is written for plugin API ${LEGENDRE_PLUGIN_API_VERSION}; "
                        "the KoopmanWorkbench SDK found in ${KoopmanWorkbench_DIR} speaks "
                        "${KoopmanWorkbench_PLUGIN_API_VERSION} (docs/plugins.md: API versions)")
endif()

set(CMAKE_AUTOMOC ON)
qt_add_plugin(legendre_basis)
target_sources(legendre_basis PRIVATE LegendreBasis.h LegendreBasis.cpp LegendreBasisPlugin.cpp
                                      legendre.json)
target_link_libraries(legendre_basis PRIVATE KoopmanWorkbench::sdk)
# The plugin lands next to its build folder's top, ready for KOOPMAN_PLUGIN_PATH or
# --plugin-dir; `cmake --install` puts it under the plugin project's own prefix.
set_target_properties(legendre_basis PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}")
include(GNUInstallDirs)
install(TARGETS legendre_basis LIBRARY DESTINATION "${CMAKE_INSTALL_LIBDIR}/koopman-workbench/plugins")
