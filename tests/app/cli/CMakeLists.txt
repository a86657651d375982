# koopman-cli fit and predict end to end, on the built binary and the build tree's plugins.
kw_add_test(test_fit_predict_cli SOURCES FitPredictCliTest.cpp
            LIBS koopman_evaluation koopman_registry LABELS app cli)
if(TARGET koopman-cli)
    add_dependencies(test_fit_predict_cli koopman-cli)
endif()
foreach(plugin kw_basis_monomial kw_basis_gaussian kw_model_linear kw_model_nonlinear)
    if(TARGET ${plugin})
        add_dependencies(test_fit_predict_cli ${plugin})
    endif()
endforeach()

# The options of fit and sweep generated from the plugins' schemas.
kw_add_test(test_parameter_options_cli SOURCES ParameterOptionsCliTest.cpp
            LIBS koopman_registry LABELS app cli)
if(TARGET koopman-cli)
    add_dependencies(test_parameter_options_cli koopman-cli)
endif()
foreach(plugin kw_basis_monomial kw_basis_gaussian kw_model_linear kw_model_ssm)
    if(TARGET ${plugin})
        add_dependencies(test_parameter_options_cli ${plugin})
    endif()
endforeach()

# The progress line of long fits and sweeps.
kw_add_test(test_progress_line SOURCES ProgressLineTest.cpp LIBS koopman_cli LABELS app cli)

# koopman-cli analyze: its numbers reproduced from MODEL.json read from disk (docs/analysis.md).
kw_add_test(test_analyze_cli SOURCES AnalyzeCliTest.cpp LIBS koopman_registry LABELS app cli)
if(TARGET koopman-cli)
    add_dependencies(test_analyze_cli koopman-cli)
endif()
foreach(plugin kw_basis_monomial kw_model_linear kw_model_nonlinear kw_model_ssm)
    if(TARGET ${plugin})
        add_dependencies(test_analyze_cli ${plugin})
    endif()
endforeach()

# The bad-input corpus of issue 12 (tests/data/bad/ plus generated cases): one stderr line
# naming the file, non-zero exit, no signal, no hang (docs/hardening.md).
kw_add_test(test_bad_input_corpus SOURCES BadInputCorpusTest.cpp
            LIBS koopman_data PkgConfig::MATIO LABELS app cli)
if(TARGET koopman-cli)
    add_dependencies(test_bad_input_corpus koopman-cli)
endif()
foreach(plugin kw_basis_monomial kw_basis_gaussian kw_model_linear)
    if(TARGET ${plugin})
        add_dependencies(test_bad_input_corpus ${plugin})
    endif()
endforeach()

# koopman-cli export: .mat (read back through matio) and .npz (unzipped, .npy headers parsed
# by the test) equal MODEL.json bit for bit (docs/export.md).
kw_add_test(test_export_cli SOURCES ExportCliTest.cpp LIBS PkgConfig::MATIO nlohmann_json::nlohmann_json
            LABELS app cli)
if(TARGET koopman-cli)
    add_dependencies(test_export_cli koopman-cli)
endif()
foreach(plugin kw_basis_monomial kw_basis_hermite kw_basis_gaussian kw_basis_fourier
        kw_model_linear kw_model_bilinear kw_model_nonlinear kw_model_ssm)
    if(TARGET ${plugin})
        add_dependencies(test_export_cli ${plugin})
    endif()
endforeach()

# Sweeps on a cluster (docs/cluster.md): 3 shards merged equal the unsharded sweep's report
# byte for byte apart from timings; the merge's refusals; the Slurm script's dry run.
kw_add_test(test_sweep_shard_cli SOURCES SweepShardCliTest.cpp LIBS nlohmann_json::nlohmann_json
            LABELS app cli TIMEOUT 1200)
target_compile_definitions(test_sweep_shard_cli PRIVATE KW_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
if(TARGET koopman-cli)
    add_dependencies(test_sweep_shard_cli koopman-cli)
endif()
foreach(plugin kw_basis_monomial kw_basis_hermite kw_model_linear kw_model_bilinear kw_model_ssm)
    if(TARGET ${plugin})
        add_dependencies(test_sweep_shard_cli ${plugin})
    endif()
endforeach()

# koopman-cli export --c-header (docs/export.md, "C header"): the generated header compiled by
# the host C compiler in double and float reproduces predict's free run (1e-12 and 1e-5 of the
# outputs' range); models it cannot hold are refused. Skips without a C compiler.
set(kw_c_header_plugins kw_basis_monomial kw_basis_hermite kw_basis_gaussian kw_basis_fourier
    kw_basis_sparse_fourier kw_model_linear kw_model_bilinear kw_model_nonlinear kw_model_ssm)
kw_add_test(test_c_header_cli SOURCES CHeaderCliTest.cpp CHeaderSupport.h LIBS koopman_data
            LABELS app cli export TIMEOUT 900)
target_compile_definitions(test_c_header_cli PRIVATE KW_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# The header compiled by avr-gcc for the atmega2560 in float: flash and RAM reported and held
# to the chip's 256 KiB and 8 KiB. Label "firmware" as the firmware build; skips without avr-gcc.
kw_add_test(test_c_header_avr SOURCES CHeaderAvrTest.cpp CHeaderSupport.h
            LABELS firmware export TIMEOUT 600)
target_compile_definitions(test_c_header_avr PRIVATE KW_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
foreach(test test_c_header_cli test_c_header_avr)
    if(TARGET koopman-cli)
        add_dependencies(${test} koopman-cli)
    endif()
    foreach(plugin ${kw_c_header_plugins})
        if(TARGET ${plugin})
            add_dependencies(${test} ${plugin})
        endif()
    endforeach()
endforeach()

# koopman-cli control (docs/control.md): KLMs fitted on excitation sessions of both virtual
# arms track the shipped references (tracking NRMSE <= 0.10, no late solve), the recorded run
# rescored from its file, the refusals.
kw_add_test(test_control_cli SOURCES ControlCliTest.cpp LIBS nlohmann_json::nlohmann_json
            LABELS app cli control TIMEOUT 600)
target_compile_definitions(test_control_cli PRIVATE KW_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
if(TARGET koopman-cli)
    add_dependencies(test_control_cli koopman-cli)
endif()
foreach(plugin kw_basis_monomial kw_model_linear kw_model_bilinear kw_model_nonlinear)
    if(TARGET ${plugin})
        add_dependencies(test_control_cli ${plugin})
    endif()
endforeach()
