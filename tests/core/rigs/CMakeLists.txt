# The excitation of METHOD.md §9, the virtual rigs and the sessions they record; the CLI's
# `excite` and `simulate` run as a user runs them.
kw_add_test(test_excitation SOURCES ExcitationTest.cpp LIBS koopman_rigs LABELS core rigs)
kw_add_test(test_soft2d_rig SOURCES Soft2dRigTest.cpp LIBS koopman_rigs LABELS core rigs)
kw_add_test(test_soft3d_rig SOURCES Soft3dRigTest.cpp LIBS koopman_rigs LABELS core rigs)
kw_add_test(test_rig_session SOURCES RigSessionTest.cpp LIBS koopman_rigs LABELS core rigs)
kw_add_test(test_rig_measure SOURCES RigMeasureTest.cpp LIBS koopman_rigs LABELS core rigs)
kw_add_test(test_rig_cli SOURCES RigCliTest.cpp LIBS koopman_data LABELS cli rigs)
add_dependencies(test_rig_cli koopman-cli)

# KNM vs SSM on the demo sessions, through the real plugins of the build tree.
kw_add_test(test_rig_ordering SOURCES RigOrderingTest.cpp
            LIBS koopman_rigs koopman_evaluation koopman_registry LABELS core rigs)
foreach(plugin kw_basis_monomial kw_model_nonlinear kw_model_ssm)
    if(TARGET ${plugin})
        add_dependencies(test_rig_ordering ${plugin})
    endif()
endforeach()
