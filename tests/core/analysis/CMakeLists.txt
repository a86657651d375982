# The model analysis (docs/analysis.md): modes against closed forms, the frequency response
# against two other routes, the horizon curve and the residual correlations on scripted models.
kw_add_test(test_model_analysis SOURCES ModelAnalysisTest.cpp
            LIBS koopman_analysis LABELS core analysis)
target_include_directories(test_model_analysis PRIVATE "${CMAKE_SOURCE_DIR}/tests/core/evaluation")
