# The parameter schema (koopman/schema): one spec's validate/parse and its messages, the
# metadata of the real plugins read through it, where each parameter lives in a ModelConfig,
# and ModelConfig's one serialized form (old layouts included).
kw_add_test(test_parameter_schema SOURCES ParameterSchemaTest.cpp
            LIBS koopman_models koopman_registry LABELS core schema)
kw_add_test(test_model_config_json SOURCES ModelConfigJsonTest.cpp LIBS koopman_models
            LABELS core schema)
foreach(plugin kw_basis_monomial kw_basis_hermite kw_basis_gaussian kw_basis_fourier
               kw_basis_sparse_fourier kw_model_linear kw_model_bilinear kw_model_nonlinear
               kw_model_ssm)
    if(TARGET ${plugin})
        add_dependencies(test_parameter_schema ${plugin})
    endif()
endforeach()
kw_add_test(test_no_cli_flags_in_core SOURCES NoCliFlagsInCoreTest.cpp LIBS Qt6::Core
            LABELS core schema)
