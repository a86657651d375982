# Koopman Workbench — EDMD Koopman models of soft robots (GPL-3.0-or-later).
cmake_minimum_required(VERSION 3.25)
project(KoopmanWorkbench VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Data-driven Koopman modeling workbench for soft robots")

option(KW_BUILD_GUI "Build the koopman-workbench desktop application" ON)
option(KW_BUILD_TESTS "Build the Qt Test suites" ON)
option(KW_BUILD_BENCH "Build the benchmarks (tests/bench, not gated in CI)" OFF)
option(KW_UNITY_BUILD "Compile each target as a few unity translation units" OFF)
# The engine alone: core/ with only Eigen, nlohmann-json and matio (Qt is not even looked
# for), and the Qt-free checks of tests/qtfree. No plugins, app or Qt Test suites.
option(KW_CORE_ONLY "Build only the Qt-free core libraries and their Qt-free check" OFF)
# libFuzzer targets of the readers (tests/fuzz); core-only, clang: the `fuzz` preset.
option(KW_FUZZ "Build the libFuzzer targets (needs KW_CORE_ONLY and clang)" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
if(KW_UNITY_BUILD)
    set(CMAKE_UNITY_BUILD ON)
    set(CMAKE_UNITY_BUILD_BATCH_SIZE 8)
endif()
find_program(KW_CCACHE ccache)
if(KW_CCACHE)
    set(CMAKE_CXX_COMPILER_LAUNCHER "${KW_CCACHE}")
endif()

include(GNUInstallDirs)
# Everything lands in predictable folders of the build tree: the plugin registry searches
# ${CMAKE_BINARY_DIR}/plugins, and the binaries find the core libraries next to them.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/lib")
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/lib")
set(KW_PLUGIN_OUTPUT_DIR "${CMAKE_BINARY_DIR}/plugins")
set(KW_PLUGIN_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/koopman-workbench/plugins")
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
# Everything installed belongs to the `runtime` component (the koopman-workbench .deb) unless
# it says otherwise; the SDK for outside plugins is the `dev` component (packaging/sdk).
set(CMAKE_INSTALL_DEFAULT_COMPONENT_NAME runtime)
# `cpack` packs the tree as it was built and never builds it first (its preinstall step
# would otherwise rebuild `all`, tests included, while the package test runs beside others).
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY ON)

if(NOT KW_CORE_ONLY)
    set(CMAKE_AUTOMOC ON)
    find_package(Qt6 6.4 REQUIRED COMPONENTS Core Gui Widgets PrintSupport SerialPort Svg Test)
    find_package(QCustomPlotQt6 REQUIRED)
endif()
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)
# The .npz export's zip (core/src/export): Debian's libzip-dev.
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip)

# Warnings for our own targets only (never global flags).
add_library(kw_warnings INTERFACE)
target_compile_options(kw_warnings INTERFACE -Wall -Wextra -Wpedantic -Wno-deprecated-copy)

# Provenance: the commit a report was produced from.
execute_process(COMMAND git rev-parse --short=12 HEAD
                WORKING_DIRECTORY "${CMAKE_SOURCE_DIR}" OUTPUT_VARIABLE KW_GIT_COMMIT
                OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT KW_GIT_COMMIT)
    set(KW_GIT_COMMIT "unknown")
endif()

add_subdirectory(core)
include(cmake/QtFreeCore.cmake)
if(KW_CORE_ONLY)
    # What a machine without Qt can build and run: the six core libraries and one plain C++
    # check of the engine (tests/qtfree); the Qt Test suites need QtTest.
    kw_check_core_links_qt_free()
    if(KW_BUILD_TESTS)
        enable_testing()
        add_subdirectory(tests/qtfree)
    endif()
    if(KW_FUZZ)
        add_subdirectory(tests/fuzz)
    endif()
    return()
endif()
add_subdirectory(plugins)
add_subdirectory(app)
# Before the tests: the package suites read what packaging/ installs (KW_SDK_HEADERS, …).
add_subdirectory(packaging)
if(KW_BUILD_TESTS OR KW_BUILD_BENCH)
    enable_testing()
    add_subdirectory(tests)
endif()

# kw_runtime: what a user runs (the CLI, the GUI, every plugin) without the tests.
get_property(kw_plugin_targets GLOBAL PROPERTY KW_PLUGIN_TARGETS)
add_custom_target(kw_runtime)
add_dependencies(kw_runtime koopman-cli ${kw_plugin_targets})
if(TARGET koopman-workbench)
    add_dependencies(kw_runtime koopman-workbench)
endif()

# The core libraries link no Qt, whatever a later folder added to them.
kw_check_core_links_qt_free()
