# libkoopman-*: the numerical core. Eigen, nlohmann-json, matio, OpenBLAS/LAPACKE and std;
# no Qt at all (the check at the end of the top level and tests/qtfree keep it so). The one
# piece that sees Qt is koopman_plugin: the Qt plugin interfaces (include/koopman/plugin/),
# which adapt plugins to the core's plain BasisFactory / ModelFactory.
#
# One shared library per concern, linked in the direction of the dependencies:
#   data (+prep) <- lifting <- models <- evaluation <- analysis ;  data <- rigs, export ;  protocol (freestanding)
# Each folder's sources are picked up by a glob so that adding a file to a concern needs no
# edit here; the libraries themselves and their links are spelled out.

function(kw_core_library name dir)
    cmake_parse_arguments(ARG "" "" "PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
    file(GLOB sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/${dir}/*.cpp")
    foreach(extra IN LISTS ARG_UNPARSED_ARGUMENTS)
        file(GLOB more CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/${extra}/*.cpp")
        list(APPEND sources ${more})
    endforeach()
    if(NOT sources)
        # A concern whose sources have not been written yet is headers only.
        add_library(${name} INTERFACE)
        target_include_directories(${name} INTERFACE
            $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
        target_link_libraries(${name} INTERFACE ${ARG_PUBLIC_DEPS})
        return()
    endif()
    add_library(${name} SHARED ${sources})
    add_library(koopman::${dir} ALIAS ${name})
    string(REPLACE "_" "-" output "${name}")
    set_target_properties(${name} PROPERTIES OUTPUT_NAME "${output}"
                          VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
    target_include_directories(${name} PUBLIC
        $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
        $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    target_compile_features(${name} PUBLIC cxx_std_17)
    target_link_libraries(${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE kw_warnings ${ARG_PRIVATE_DEPS})
    # No QObject lives here: no moc (and the same compile lines with and without Qt, so the
    # core-only build shares the compiler cache).
    set_target_properties(${name} PROPERTIES AUTOMOC OFF AUTOUIC OFF AUTORCC OFF)
    # The runtime only: no unversioned .so link (nothing outside links these libraries).
    install(TARGETS ${name} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} NAMELINK_SKIP)
endfunction()

# zlib (matio's own dependency): the .mat structure check inflates compressed variables.
find_package(ZLIB REQUIRED)
kw_core_library(koopman_data data prep
    PUBLIC_DEPS Eigen3::Eigen nlohmann_json::nlohmann_json
    PRIVATE_DEPS PkgConfig::MATIO ZLIB::ZLIB)
kw_core_library(koopman_lifting lifting PUBLIC_DEPS koopman_data)
# The fit's dense kernels (Gram, cross products, eigen and Cholesky solves) run on Debian's
# OpenBLAS, which picks the CPU's kernels at run time, and LAPACKE (models/Blas.cpp).
pkg_check_modules(OPENBLAS REQUIRED IMPORTED_TARGET openblas)
pkg_check_modules(LAPACKE REQUIRED IMPORTED_TARGET lapacke)
kw_core_library(koopman_models models schema PUBLIC_DEPS koopman_lifting
    PRIVATE_DEPS PkgConfig::OPENBLAS PkgConfig::LAPACKE)
kw_core_library(koopman_evaluation evaluation PUBLIC_DEPS koopman_models)
# The analysis of a fitted model: modes, frequency response, horizon curve, residuals.
kw_core_library(koopman_analysis analysis PUBLIC_DEPS koopman_evaluation)
# Saved models for other tools: MATLAB .mat through matio, NumPy .npz through libzip.
kw_core_library(koopman_export export PUBLIC_DEPS koopman_data
    PRIVATE_DEPS PkgConfig::MATIO PkgConfig::LIBZIP)
kw_core_library(koopman_rigs rigs PUBLIC_DEPS koopman_data)
# Koopman MPC (METHOD.md §10): its box-constrained QPs go to ALGLIB's minqp (Debian
# libalglib-dev, whose CMake config gives only a library and an include folder), privately.
find_package(ALGLIB CONFIG REQUIRED)
if(NOT TARGET kw_alglib)
    add_library(kw_alglib INTERFACE IMPORTED)
    target_include_directories(kw_alglib SYSTEM INTERFACE ${ALGLIB_INCLUDE_DIRS})
    target_link_libraries(kw_alglib INTERFACE ${ALGLIB_LIB})
endif()
kw_core_library(koopman_control control PUBLIC_DEPS koopman_evaluation koopman_rigs
    PRIVATE_DEPS kw_alglib koopman_protocol)
kw_core_library(koopman_protocol protocol PRIVATE_DEPS koopman_data)
get_target_property(kw_protocol_type koopman_protocol TYPE)
if(kw_protocol_type STREQUAL "INTERFACE_LIBRARY")
    target_include_directories(koopman_protocol INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/freestanding)
else()
    target_include_directories(koopman_protocol PUBLIC
        $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/freestanding>)
endif()

# Everything of the core, for the app and the tests: Qt-free.
set(KW_CORE_LIBRARIES koopman_data koopman_lifting koopman_models koopman_evaluation koopman_analysis koopman_export
    koopman_rigs koopman_control koopman_protocol)
set(KW_CORE_LIBRARIES ${KW_CORE_LIBRARIES} PARENT_SCOPE)
add_library(koopman_core INTERFACE)
add_library(koopman::core ALIAS koopman_core)
target_link_libraries(koopman_core INTERFACE ${KW_CORE_LIBRARIES})

# koopman_plugin: the Qt plugin interfaces (BasisPlugin, ModelPlugin with their IIDs) and the
# adapters that make the core's factories Qt plugins. What a plugin depends on, and what the
# registry qobject_casts to; headers only. Not part of a core-only build.
if(NOT KW_CORE_ONLY)
    add_library(koopman_plugin INTERFACE)
    add_library(koopman::plugin ALIAS koopman_plugin)
    target_link_libraries(koopman_plugin INTERFACE koopman_models Qt6::Core)
endif()
