kw_add_test(test_ssm_model SOURCES StateSpaceModelTest.cpp
            LIBS koopman_models koopman_data LABELS core ssm)
# The plugin end to end: registry, runFit on the conformance session, MODEL.json round trip.
kw_add_test(test_ssm_plugin SOURCES SsmPluginTest.cpp
            LIBS koopman_evaluation koopman_registry LABELS core ssm plugins)
if(TARGET kw_model_ssm)
    add_dependencies(test_ssm_plugin kw_model_ssm)
endif()
# Against SLICOT: the committed oracle numbers of tests/data/ssm-oracle (tests/oracle/).
kw_add_test(test_ssm_oracle SOURCES SsmOracleTest.cpp
            LIBS koopman_evaluation koopman_registry LABELS core ssm plugins)
if(TARGET kw_model_ssm)
    add_dependencies(test_ssm_oracle kw_model_ssm)
endif()
