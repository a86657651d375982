# The job slot behind every job off the GUI thread (fits, sweeps, trace simulation), and the
# JobRunner's fits and sweeps through it on the real plugins of the build tree.
kw_add_test(test_job_slot SOURCES JobSlotTest.cpp LIBS koopman_jobs LABELS app jobs)
kw_add_test(test_job_runner SOURCES JobRunnerTest.cpp LIBS koopman_jobs LABELS app jobs)
foreach(plugin kw_basis_monomial kw_model_linear)
    if(TARGET ${plugin})
        add_dependencies(test_job_runner ${plugin})
    endif()
endforeach()
