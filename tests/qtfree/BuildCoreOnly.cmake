# cmake -DSOURCE_DIR=… -DBUILD_DIR=… [-DGENERATOR=… -DBUILD_TYPE=… -DCXX_COMPILER=…
#       -DCXX_FLAGS=… -DLINKER_FLAGS=… -DEXE_LINKER_FLAGS=…] -P BuildCoreOnly.cmake
#
# The core with only Eigen, nlohmann-json and matio: configure SOURCE_DIR with KW_CORE_ONLY=ON
# and every Qt package disabled (a find_package(Qt6) or a Qt6:: target anywhere on that path
# fails the configure), build everything it defines (the six core libraries and
# core_engine_check), and run its tests.
cmake_minimum_required(VERSION 3.25)
foreach(var SOURCE_DIR BUILD_DIR)
    if(NOT ${var})
        message(FATAL_ERROR "BuildCoreOnly: pass -D${var}=…")
    endif()
endforeach()

function(kw_run what)
    execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc)
    if(NOT rc EQUAL 0)
        message(FATAL_ERROR "core-only build: ${what} failed (${rc})")
    endif()
endfunction()

set(configure ${CMAKE_COMMAND} -S "${SOURCE_DIR}" -B "${BUILD_DIR}" --no-warn-unused-cli
    -DKW_CORE_ONLY=ON -DKW_BUILD_TESTS=ON
    -DCMAKE_DISABLE_FIND_PACKAGE_Qt6=ON -DCMAKE_DISABLE_FIND_PACKAGE_Qt5=ON
    -DCMAKE_DISABLE_FIND_PACKAGE_QCustomPlotQt6=ON)
if(GENERATOR)
    list(APPEND configure -G "${GENERATOR}")
endif()
if(BUILD_TYPE)
    list(APPEND configure -DCMAKE_BUILD_TYPE=${BUILD_TYPE})
endif()
if(CXX_COMPILER)
    list(APPEND configure -DCMAKE_CXX_COMPILER=${CXX_COMPILER})
endif()
list(APPEND configure "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}" "-DCMAKE_SHARED_LINKER_FLAGS=${LINKER_FLAGS}"
     "-DCMAKE_EXE_LINKER_FLAGS=${EXE_LINKER_FLAGS}")

kw_run("configure" ${configure})
kw_run("build" ${CMAKE_COMMAND} --build "${BUILD_DIR}" --parallel 2)

# Nothing Qt may have slipped into what was built: no Qt library among the linked ones.
file(GLOB built "${BUILD_DIR}/lib/libkoopman-*.so*" "${BUILD_DIR}/bin/core_engine_check")
find_program(READELF readelf)
if(READELF)
    foreach(f IN LISTS built)
        if(IS_SYMLINK "${f}")
            continue()
        endif()
        execute_process(COMMAND ${READELF} -d "${f}" OUTPUT_VARIABLE dynamic)
        if(dynamic MATCHES "libQt")
            message(FATAL_ERROR "core-only build: ${f} needs a Qt library")
        endif()
    endforeach()
endif()

kw_run("tests" ${CMAKE_CTEST_COMMAND} --test-dir "${BUILD_DIR}" --output-on-failure)
