target_sources(hps_engine
  PRIVATE
    basis_samples.cpp
    adaptive_sparse_grid.cpp
    distribution.cpp
    leja.cpp
    leja_interpolation.cpp
    expansion.cpp
    fourth_power_quadrature.cpp
    projection.cpp
    germ.cpp
    moment_error.cpp
    grid.cpp
    multi_index_set.cpp
    orthonormal_polynomials.cpp
    polynomial_basis.cpp
    quadrature.cpp
    smolyak_grid.cpp
    truncated_normal.cpp
    truncated_normal_rule.cpp
    element_grid.cpp
    sparse_regression.cpp
    sparse_expansion.cpp
    sampled_moments.cpp
    control_variate.cpp
    control_variate_coefficient.cpp
    pick_freeze_sobol.cpp
    # Private helpers: included by the .cpp files only.
    detail/boost_policy.hpp
    detail/checks.hpp
  PUBLIC FILE_SET HEADERS BASE_DIRS ${PROJECT_SOURCE_DIR}/engine FILES
    basis_samples.hpp
    adaptive_sparse_grid.hpp
    distribution.hpp
    leja.hpp
    leja_interpolation.hpp
    expansion.hpp
    fourth_power_quadrature.hpp
    projection.hpp
    germ.hpp
    moment_error.hpp
    grid.hpp
    multi_index_set.hpp
    orthonormal_polynomials.hpp
    polynomial_basis.hpp
    quadrature.hpp
    smolyak_grid.hpp
    truncated_normal.hpp
    truncated_normal_rule.hpp
    element_grid.hpp
    sparse_regression.hpp
    sparse_expansion.hpp
    sampled_moments.hpp
    control_variate.hpp
    control_variate_coefficient.hpp
    pick_freeze_sobol.hpp)

# The surrogate's product sums with a separate multiply and add on every CPU
# (basis_samples.hpp): no contraction into fused multiply-adds. Its own
# translation unit, outside the unity batches, so the flag reaches nothing else.
set_source_files_properties(basis_samples.cpp TARGET_DIRECTORY hps_engine PROPERTIES
  COMPILE_OPTIONS -ffp-contract=off SKIP_UNITY_BUILD_INCLUSION ON)
