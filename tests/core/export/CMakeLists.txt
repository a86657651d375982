# The C-header generator on its own (docs/export.md, "C header"): what the header holds,
# checked against MODEL.json's numbers, and the fields and models it refuses, named.
kw_add_test(test_c_header_export SOURCES CHeaderExportTest.cpp LIBS koopman_export
            LABELS core export)
