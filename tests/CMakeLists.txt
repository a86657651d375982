# Qt Test suites, one QObject test class a file, each registered through kw_add_test so that
# every test runs headless (QT_QPA_PLATFORM=offscreen) and links the library under test.

# Where the tests find things. ../shared sits next to the checkout on developer machines and in
# CI, but not in a user's fresh clone: tests that read it QSKIP when it is absent.
set(KW_TEST_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/data")
get_filename_component(KW_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" ABSOLUTE)
set(KW_TEST_PLUGIN_DIR "${CMAKE_BINARY_DIR}/test-plugins")
# Sanitized builds (the debug-asan preset) run 2–5x slower: their timeouts scale with it, so a
# timeout there still means a hang, not a slow instrumented loop.
set(KW_TEST_TIMEOUT_SCALE 1)
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=")
    set(KW_TEST_TIMEOUT_SCALE 4)
endif()
# Qt Test's own watchdog (5 min per test function) scales too: a sanitized GUI or sweep test
# function beside another test on two cores can take longer than that without hanging.
math(EXPR KW_QTEST_FUNCTION_TIMEOUT "300000 * ${KW_TEST_TIMEOUT_SCALE}")

# kw_add_test(<name> SOURCES <files...> LIBS <libs...> [LABELS <labels...>] [TIMEOUT <s>])
function(kw_add_test name)
    cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
    add_executable(${name} ${ARG_SOURCES})
    target_link_libraries(${name} PRIVATE Qt6::Test kw_warnings ${ARG_LIBS})
    target_include_directories(${name} PRIVATE "${CMAKE_SOURCE_DIR}/tests/support")
    target_compile_definitions(${name} PRIVATE
        KW_TEST_DATA_DIR="${KW_TEST_DATA_DIR}"
        KW_SHARED_DIR="${KW_SHARED_DIR}"
        KW_PLUGIN_DIR="${KW_PLUGIN_OUTPUT_DIR}"
        KW_TEST_PLUGIN_DIR="${KW_TEST_PLUGIN_DIR}"
        KW_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
    add_test(NAME ${name} COMMAND ${name})
    if(NOT ARG_TIMEOUT)
        set(ARG_TIMEOUT 300)
    endif()
    math(EXPR ARG_TIMEOUT "${ARG_TIMEOUT} * ${KW_TEST_TIMEOUT_SCALE}")
    set_tests_properties(${name} PROPERTIES
        ENVIRONMENT "QT_QPA_PLATFORM=offscreen;KW_TEST_TIMEOUT_SCALE=${KW_TEST_TIMEOUT_SCALE};QTEST_FUNCTION_TIMEOUT=${KW_QTEST_FUNCTION_TIMEOUT}"
        TIMEOUT ${ARG_TIMEOUT}
        LABELS "${ARG_LABELS}")
endfunction()

# Every folder under tests/ with a CMakeLists.txt is a group of suites (data/ holds fixtures,
# bench/ the benchmarks, built only with KW_BUILD_BENCH).
file(GLOB_RECURSE lists CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt")
foreach(list IN LISTS lists)
    get_filename_component(dir "${list}" DIRECTORY)
    if(dir MATCHES "/bench$" AND NOT KW_BUILD_BENCH)
        continue()
    endif()
    if(NOT dir MATCHES "/bench$" AND NOT KW_BUILD_TESTS)
        continue()
    endif()
    add_subdirectory("${dir}")
endforeach()
