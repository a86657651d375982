# libFuzzer targets for every reader of outside bytes (issue 12): the plain CSV, a session
# folder, the .mat import, a saved model and the rig protocol (docs/sanitizers-and-fuzzing.md).
#  - KW_FUZZ=ON (the `fuzz` preset: core only, clang, -fsanitize=fuzzer-no-link,address,
#    undefined): fuzz_<target>, run by packaging/fuzz.sh for a bounded time per target.
#  - the normal test build: replay_<target> runs the same target once on every seed of
#    corpus/<target>/ and every regression input of tests/data/bad/fuzz/<target>/ (a test,
#    so the ASan suite replays them too).
set(kw_fuzz_targets Csv Session Mat Model Frames)
foreach(target IN LISTS kw_fuzz_targets)
    string(TOLOWER "${target}" lower)
    if(KW_FUZZ)
        if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
            message(FATAL_ERROR "KW_FUZZ needs clang (CMAKE_CXX_COMPILER=clang++)")
        endif()
        set(exe fuzz_${lower})
        add_executable(${exe} Fuzz${target}.cpp FuzzSupport.h)
        target_link_options(${exe} PRIVATE -fsanitize=fuzzer)
    else()
        set(exe replay_${lower})
        add_executable(${exe} Fuzz${target}.cpp FuzzSupport.h ReplayMain.cpp)
        add_test(NAME test_fuzz_replay_${lower}
                 COMMAND ${exe} "${CMAKE_CURRENT_SOURCE_DIR}/corpus/${lower}"
                         "${CMAKE_SOURCE_DIR}/tests/data/bad/fuzz/${lower}")
        set_tests_properties(test_fuzz_replay_${lower} PROPERTIES LABELS "fuzz" TIMEOUT 120)
        if(lower STREQUAL "mat")
            # A hostile .mat names a 100 GB variable and libmatio callocs it: that NULL is the
            # refusal under test, but ASan would abort on the request instead (as fuzz.sh).
            set_tests_properties(test_fuzz_replay_${lower} PROPERTIES ENVIRONMENT_MODIFICATION
                "ASAN_OPTIONS=string_append::allocator_may_return_null=1")
        endif()
    endif()
    target_link_libraries(${exe} PRIVATE koopman_evaluation koopman_protocol)
    target_include_directories(${exe} PRIVATE "${CMAKE_SOURCE_DIR}/tests/support")
    set_target_properties(${exe} PROPERTIES AUTOMOC OFF)
endforeach()
