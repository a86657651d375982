# The Koopman models (KLM, KBM, KNM): least squares, fits against systems with known answers,
# rollouts, saving, sizing, and the plugins through the registry.
set(kw_models_libs koopman_models koopman_lifting koopman_data)
kw_add_test(test_blas SOURCES BlasTest.cpp LIBS ${kw_models_libs} LABELS core models)
kw_add_test(test_least_squares SOURCES LeastSquaresTest.cpp LIBS ${kw_models_libs}
            LABELS core models)
kw_add_test(test_regression_diagnostics SOURCES RegressionDiagnosticsTest.cpp
            LIBS ${kw_models_libs} LABELS core models)
kw_add_test(test_lifted_models SOURCES LiftedModelTest.cpp LIBS ${kw_models_libs}
            LABELS core models)
kw_add_test(test_nonlinear_model SOURCES NonlinearModelTest.cpp LIBS ${kw_models_libs}
            LABELS core models)
kw_add_test(test_kernel_route SOURCES KernelRouteTest.cpp LIBS ${kw_models_libs}
            LABELS core models)
kw_add_test(test_model_sizing SOURCES ModelSizingTest.cpp LIBS ${kw_models_libs}
            LABELS core models)
kw_add_test(test_model_plugins SOURCES ModelPluginsTest.cpp LIBS ${kw_models_libs} koopman_registry
            LABELS core models plugins)
foreach(plugin kw_model_linear kw_model_bilinear kw_model_nonlinear kw_basis_monomial
               kw_basis_gaussian)
    if(TARGET ${plugin})
        add_dependencies(test_model_plugins ${plugin})
    endif()
endforeach()
