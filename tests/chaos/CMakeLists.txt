hps_add_test(test_chaos_orthonormal_polynomials test_orthonormal_polynomials.cpp)
hps_add_test(test_chaos_quadrature test_quadrature.cpp)
hps_add_test(test_chaos_distribution test_distribution.cpp)
hps_add_test(test_chaos_multi_index_set test_multi_index_set.cpp)
hps_add_test(test_chaos_grids test_grids.cpp)
hps_add_test(test_chaos_expansion test_expansion.cpp)
hps_add_test(test_chaos_no_allocation test_no_allocation.cpp)
# Counts heap allocations inside the engine (see the test's header). The
# mangled names are operator new(std::size_t) and operator new[](std::size_t).
target_link_options(test_chaos_no_allocation PRIVATE
  -Wl,--wrap=malloc,--wrap=realloc,--wrap=_Znwm,--wrap=_Znam)
hps_add_test(test_chaos_moment_error test_moment_error.cpp)
hps_add_test(test_chaos_leja test_leja.cpp)
hps_add_test(test_chaos_adaptive_sparse_grid test_adaptive_sparse_grid.cpp)
