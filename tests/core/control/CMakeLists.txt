# Koopman MPC (METHOD.md §10) against closed forms, and REF.csv's reader (docs/control.md).
kw_add_test(test_koopman_mpc SOURCES KoopmanMpcTest.cpp LIBS koopman_control LABELS core control)
kw_add_test(test_control_reference SOURCES ReferenceTest.cpp LIBS koopman_control
            LABELS core control)
kw_add_test(test_reference_generator SOURCES ReferenceGeneratorTest.cpp LIBS koopman_control
            LABELS core control)
kw_add_test(test_control_loop_plan SOURCES ControlLoopPlanTest.cpp LIBS koopman_control
            LABELS core control)
