# The job slot behind every job off the GUI thread (fits, sweeps, trace simulation).
kw_add_test(test_job_slot SOURCES JobSlotTest.cpp LIBS koopman_jobs LABELS app jobs)
