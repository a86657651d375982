# Data layer suites: session load/save, the recorder's store, CSV and .mat import, validation,
# parts, scaling, delay embedding and snapshot pairs.
kw_add_test(test_data_parts SOURCES PartsTest.cpp LIBS koopman_data LABELS core data)
kw_add_test(test_data_scaling SOURCES ScalingTest.cpp LIBS koopman_data LABELS core data)
kw_add_test(test_data_delay_embedding SOURCES DelayEmbeddingTest.cpp LIBS koopman_data
            LABELS core data)
kw_add_test(test_data_snapshot_pairs SOURCES SnapshotPairsTest.cpp LIBS koopman_data
            LABELS core data)
kw_add_test(test_data_session_round_trip SOURCES SessionRoundTripTest.cpp LIBS koopman_data
            LABELS core data)
kw_add_test(test_data_mat_import SOURCES MatImportTest.cpp LIBS koopman_data PkgConfig::MATIO
            LABELS core data)
kw_add_test(test_data_session_validation SOURCES SessionValidationTest.cpp LIBS koopman_data
            LABELS core data)
kw_add_test(test_data_csv_import SOURCES CsvImportTest.cpp LIBS koopman_data LABELS core data)
kw_add_test(test_data_demo_session SOURCES DemoSessionTest.cpp LIBS koopman_data LABELS core data)
kw_add_test(test_data_recording_store SOURCES RecordingStoreTest.cpp LIBS koopman_data
            LABELS core data)
# The readers' guards of docs/hardening.md (issue 12): caps, regular files, symlinks, bad runs.
kw_add_test(test_data_safe_input SOURCES SafeInputTest.cpp LIBS koopman_data LABELS core data)
