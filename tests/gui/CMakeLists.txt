kw_add_test(test_gui_workbench SOURCES MainWindowTest.cpp LIBS koopman_gui TIMEOUT 600)
get_property(kw_plugin_targets GLOBAL PROPERTY KW_PLUGIN_TARGETS)
add_dependencies(test_gui_workbench ${kw_plugin_targets})
# tests/plugins is configured after this folder, so ask for its folder, not its targets
# (add_dependencies resolves the names at generate time).
if(EXISTS "${CMAKE_SOURCE_DIR}/tests/plugins/CMakeLists.txt")
    add_dependencies(test_gui_workbench kwtest_a_constant_basis kwtest_c_wrong_api)
endif()

kw_add_test(test_gui_workspace SOURCES WorkspaceTest.cpp LIBS koopman_gui TIMEOUT 600)
add_dependencies(test_gui_workspace ${kw_plugin_targets})
kw_add_test(test_gui_setup_schema SOURCES ModelSetupSchemaTest.cpp LIBS koopman_gui)
add_dependencies(test_gui_setup_schema ${kw_plugin_targets})
if(EXISTS "${CMAKE_SOURCE_DIR}/tests/plugins/CMakeLists.txt")
    add_dependencies(test_gui_setup_schema kwtest_a_constant_basis)
endif()
kw_add_test(test_gui_guard_verdict SOURCES GuardVerdictTest.cpp LIBS koopman_gui TIMEOUT 600)
add_dependencies(test_gui_guard_verdict ${kw_plugin_targets})
kw_add_test(test_gui_results_health SOURCES ResultsHealthTest.cpp LIBS koopman_gui)
