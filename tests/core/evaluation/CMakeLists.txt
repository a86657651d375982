# Scoring (METHOD.md §7), traces, the improvement over the SSM, the memory guard, runFit and
# saved models, and the conformance vectors of METHOD.md run through the real plugins of the
# build tree.
kw_add_test(test_score SOURCES ScoreTest.cpp ScriptedModel.h LIBS koopman_evaluation
            LABELS core evaluation)
kw_add_test(test_traces SOURCES TracesTest.cpp ScriptedModel.h LIBS koopman_evaluation
            LABELS core evaluation)
kw_add_test(test_improvement SOURCES ImprovementTest.cpp LIBS koopman_evaluation
            LABELS core evaluation)
kw_add_test(test_fit_status SOURCES FitStatusTest.cpp ScriptedModel.h LIBS koopman_evaluation
            LABELS core evaluation)
kw_add_test(test_memory_budget SOURCES MemoryBudgetTest.cpp LIBS koopman_evaluation
            LABELS core evaluation)
# The live overlay's predictor, checked against the KLM's A, B, C stepped by hand (control).
kw_add_test(test_online_predictor SOURCES OnlinePredictorTest.cpp
            LIBS koopman_evaluation koopman_rigs koopman_control LABELS core evaluation)
kw_add_test(test_machine_rate SOURCES MachineRateTest.cpp LIBS koopman_evaluation
            LABELS core evaluation)
kw_add_test(test_fit_runner SOURCES FitRunnerTest.cpp ScriptedModel.h PluginFixture.h
            LIBS koopman_evaluation koopman_registry LABELS core evaluation)
kw_add_test(test_fit_progress SOURCES FitProgressTest.cpp PluginFixture.h
            LIBS koopman_evaluation koopman_registry LABELS core evaluation)
kw_add_test(test_fit_guard SOURCES FitGuardTest.cpp PluginFixture.h
            LIBS koopman_evaluation koopman_registry LABELS core evaluation)
kw_add_test(test_fit_health SOURCES FitHealthTest.cpp PluginFixture.h
            LIBS koopman_evaluation koopman_registry LABELS core evaluation)
kw_add_test(test_conformance SOURCES ConformanceTest.cpp PluginFixture.h
            LIBS koopman_evaluation koopman_registry LABELS core evaluation conformance)

# The suites load the real plugins of the build tree: build them first.
foreach(plugin kw_basis_monomial kw_basis_hermite kw_basis_gaussian kw_basis_fourier
               kw_basis_sparse_fourier kw_model_linear kw_model_bilinear kw_model_nonlinear
               kw_model_ssm)
    if(TARGET ${plugin})
        add_dependencies(test_fit_runner ${plugin})
        add_dependencies(test_conformance ${plugin})
        add_dependencies(test_fit_guard ${plugin})
        add_dependencies(test_fit_progress ${plugin})
        add_dependencies(test_fit_health ${plugin})
    endif()
endforeach()
