# Serial acquisition end to end: the recorder against the virtual rig served on a pty
# (in-process, each on its own thread), and the virtual rig's protocol endpoint line by line.
kw_add_test(test_virtual_rig_endpoint SOURCES VirtualRigEndpointTest.cpp LIBS koopman_serial
            LABELS app serial)
# The recorder through its transport seam: replayed rig byte streams, no pty.
kw_add_test(test_recorder_replay SOURCES RecorderReplayTest.cpp ReplayStreams.h LIBS koopman_serial
            LABELS app serial TIMEOUT 120)
kw_add_test(test_recorder_pty SOURCES RecorderPtyTest.cpp RigHarness.h LIBS koopman_serial
            LABELS app serial TIMEOUT 120)
# The two commands as a user runs them: koopman-cli rig on a pty, koopman-cli record, Ctrl-C.
kw_add_test(test_rig_record_cli SOURCES RigRecordCliTest.cpp LIBS koopman_serial
            LABELS app serial cli TIMEOUT 120)
add_dependencies(test_rig_record_cli koopman-cli)
# The live serial panel (app/gui/serial), offscreen, against the virtual rig.
if(TARGET koopman_gui)
    kw_add_test(test_serial_panel SOURCES SerialPanelTest.cpp LIBS koopman_gui koopman_serial
                LABELS gui serial TIMEOUT 120)
    # The live model overlay: a KLM fitted on a recorded run, drawn over the next one.
    kw_add_test(test_model_overlay SOURCES ModelOverlayTest.cpp RigHarness.h
                LIBS koopman_gui koopman_serial LABELS gui serial TIMEOUT 120)
    add_dependencies(test_model_overlay kw_basis_monomial kw_model_linear)
    # The Control tab: a KLM fitted on a recorded run controls the rig, scored and drawn.
    kw_add_test(test_control_tab SOURCES ControlTabTest.cpp RigHarness.h
                LIBS koopman_gui koopman_serial LABELS gui serial control TIMEOUT 120)
    add_dependencies(test_control_tab kw_basis_monomial kw_model_linear kw_model_nonlinear)
endif()
# koopman-cli control --port against koopman-cli rig --pty at real time (about 6 s of rig time).
kw_add_test(test_control_port_cli SOURCES ControlPortCliTest.cpp LIBS koopman_serial
            LABELS app serial cli control TIMEOUT 120)
target_compile_definitions(test_control_port_cli PRIVATE KW_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
foreach(dependency koopman-cli kw_basis_monomial kw_model_linear)
    if(TARGET ${dependency})
        add_dependencies(test_control_port_cli ${dependency})
    endif()
endforeach()
