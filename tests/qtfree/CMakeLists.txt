# The core is Qt-free and stays so (docs/architecture.md, "Qt-free engine"):
#   test_core_headers_qt_free  no Qt header reachable from core/include outside koopman/plugin/
#                              (the links are checked at configure time: cmake/QtFreeCore.cmake)
#   test_core_engine_check     the engine run without Qt: a plain C++ program (no Qt Test), so
#                              it builds in the core-only build as well as here
#   test_core_only_build       configures this tree with KW_CORE_ONLY=ON and Qt disabled, builds
#                              the core libraries and the check, and runs the check there
# Added by tests/CMakeLists.txt in the normal build and by the top level when KW_CORE_ONLY=ON
# (where kw_add_test, a Qt Test helper, does not exist).
add_test(NAME test_core_headers_qt_free
         COMMAND ${CMAKE_COMMAND} -DCORE_DIR=${CMAKE_SOURCE_DIR}/core
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/CheckQtFreeHeaders.cmake)
set_tests_properties(test_core_headers_qt_free PROPERTIES LABELS "core qtfree" TIMEOUT 60)

add_executable(core_engine_check CoreEngineCheck.cpp)
target_link_libraries(core_engine_check PRIVATE koopman_evaluation kw_warnings)
target_include_directories(core_engine_check PRIVATE "${CMAKE_SOURCE_DIR}/tests/support")
target_compile_definitions(core_engine_check PRIVATE
    KW_TEST_DATA_DIR="${CMAKE_SOURCE_DIR}/tests/data")
set_target_properties(core_engine_check PROPERTIES AUTOMOC OFF)
add_test(NAME test_core_engine_check COMMAND core_engine_check)
set_tests_properties(test_core_engine_check PROPERTIES LABELS "core qtfree" TIMEOUT 300)

if(NOT KW_CORE_ONLY)
    # A sibling of this build folder (build/release -> build/release-core-only), so that the
    # compile lines match this build's and the compiler cache serves the core from it.
    add_test(NAME test_core_only_build
             COMMAND ${CMAKE_COMMAND}
                     -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
                     -DBUILD_DIR=${CMAKE_BINARY_DIR}-core-only
                     -DGENERATOR=${CMAKE_GENERATOR}
                     -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
                     -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
                     "-DCXX_FLAGS=${CMAKE_CXX_FLAGS}"
                     "-DLINKER_FLAGS=${CMAKE_SHARED_LINKER_FLAGS}"
                     "-DEXE_LINKER_FLAGS=${CMAKE_EXE_LINKER_FLAGS}"
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/BuildCoreOnly.cmake)
    set_tests_properties(test_core_only_build PROPERTIES LABELS "core qtfree" TIMEOUT 1200
                         RUN_SERIAL TRUE)
endif()
