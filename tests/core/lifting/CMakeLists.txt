# The basis families of METHOD.md §4 and ψ of §5: dimensions, values, Gaussian centers, block
# evaluation, saving, and the five basis plugins loaded as the registry loads them.
kw_add_test(test_basis_dimensions SOURCES BasisDimensionsTest.cpp LIBS koopman_lifting
            LABELS core lifting)
kw_add_test(test_basis_values SOURCES BasisValuesTest.cpp LIBS koopman_lifting
            LABELS core lifting)
kw_add_test(test_gaussian_centers SOURCES GaussianCentersTest.cpp LIBS koopman_lifting
            LABELS core lifting conformance)
kw_add_test(test_basis_blocks_and_saving SOURCES BlockAndSaveTest.cpp LIBS koopman_lifting
            LABELS core lifting)
kw_add_test(test_basis_plugins SOURCES BasisPluginsTest.cpp
            LIBS koopman_lifting koopman_plugin LABELS core lifting plugins)
add_dependencies(test_basis_plugins kw_basis_monomial kw_basis_hermite kw_basis_gaussian
                 kw_basis_fourier kw_basis_sparse_fourier)
