# The plugin host under test: a good basis and model plugin of the tests' own, and broken
# ones (wrong IID, mismatched apiVersion, a missing symbol, a duplicate id, a plain library
# without metadata). They are built into ${KW_TEST_PLUGIN_DIR}, never into the real plugins/
# folder, so the application never sees them.
set(fixtures "${CMAKE_CURRENT_SOURCE_DIR}/fixtures")

function(kw_test_plugin target source json)
    qt_add_plugin(${target})
    target_sources(${target} PRIVATE "${fixtures}/${source}")
    target_link_libraries(${target} PRIVATE koopman_plugin)
    target_compile_definitions(${target} PRIVATE KW_FIXTURE_JSON="${json}" ${ARGN})
    set_target_properties(${target} PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${KW_TEST_PLUGIN_DIR}"
                          AUTOMOC_MOC_OPTIONS "-I${fixtures}")
endfunction()

kw_test_plugin(kwtest_a_constant_basis ConstantBasisPlugin.cpp constant_basis.json)
kw_test_plugin(kwtest_b_constant_basis_duplicate ConstantBasisPlugin.cpp constant_basis.json)
kw_test_plugin(kwtest_c_wrong_api ConstantBasisPlugin.cpp wrong_api.json)
# Built against today's headers but declaring the API before the kernel-route virtuals: a
# real plugin of that age has another vtable, so the registry must skip it.
kw_test_plugin(kwtest_c_api_one ConstantBasisPlugin.cpp api_one.json)
kw_test_plugin(kwtest_d_missing_symbol ConstantBasisPlugin.cpp constant_basis_other.json
               KW_FIXTURE_MISSING_SYMBOL)
kw_test_plugin(kwtest_e_wrong_iid WrongIidPlugin.cpp wrong_iid.json)
kw_test_plugin(kwtest_f_echo_model EchoModelPlugin.cpp echo_model.json)
add_library(kwtest_g_not_a_plugin SHARED "${fixtures}/NotAPlugin.cpp")
set_target_properties(kwtest_g_not_a_plugin PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${KW_TEST_PLUGIN_DIR}")

# A plugin with a built-in's id, in a folder of its own (as in KOOPMAN_PLUGIN_PATH): the
# built-in must win, with a warning naming both files.
kw_test_plugin(kwtest_shadow_monomial ConstantBasisPlugin.cpp shadow_monomial.json)
set_target_properties(kwtest_shadow_monomial PROPERTIES
                      LIBRARY_OUTPUT_DIRECTORY "${KW_TEST_PLUGIN_DIR}/shadow")

kw_add_test(test_plugin_registry SOURCES PluginRegistryTest.cpp LIBS koopman_registry)
add_dependencies(test_plugin_registry kwtest_a_constant_basis kwtest_b_constant_basis_duplicate
                 kwtest_c_wrong_api kwtest_c_api_one kwtest_d_missing_symbol kwtest_e_wrong_iid kwtest_f_echo_model
                 kwtest_g_not_a_plugin kwtest_shadow_monomial)
if(TARGET kw_basis_monomial)
    add_dependencies(test_plugin_registry kw_basis_monomial)
endif()
if(TARGET koopman-cli)
    add_dependencies(test_plugin_registry koopman-cli)
endif()
