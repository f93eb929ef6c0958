target_sources(hps_engine
  PRIVATE
    distribution.cpp
    expansion.cpp
    expansion_projector.cpp
    germ.cpp
    grid.cpp
    multi_index_set.cpp
    orthonormal_polynomials.cpp
    polynomial_basis.cpp
    quadrature.cpp
    smolyak_grid.cpp
    truncated_normal.cpp
    # Private helpers: included by the .cpp files only.
    detail/boost_policy.hpp
    detail/checks.hpp
  PUBLIC FILE_SET HEADERS BASE_DIRS ${PROJECT_SOURCE_DIR} FILES
    distribution.hpp
    expansion.hpp
    expansion_projector.hpp
    germ.hpp
    grid.hpp
    multi_index_set.hpp
    orthonormal_polynomials.hpp
    polynomial_basis.hpp
    quadrature.hpp
    smolyak_grid.hpp
    truncated_normal.hpp)
