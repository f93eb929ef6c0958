target_sources(hps_engine PRIVATE
    active_set_solver.cpp
    block_cholesky.cpp
    coupled_schur.cpp
    dense_product.cpp
    inequality_rows.cpp
    interior_point_solver.cpp
    kkt_system.cpp
    qp_kkt_residuals.cpp
    qp_problem.cpp
    qp_summary.cpp
    schur_complement.cpp
    working_set_kkt.cpp
  PUBLIC FILE_SET HEADERS BASE_DIRS ${PROJECT_SOURCE_DIR}/engine FILES
    active_set_solver.hpp
    block_cholesky.hpp
    block_kernels.hpp
    coupled_schur.hpp
    dense_product.hpp
    inequality_rows.hpp
    interior_point_solver.hpp
    kkt_system.hpp
    qp.hpp
    qp_kkt_residuals.hpp
    qp_options.hpp
    qp_problem.hpp
    qp_solution.hpp
    qp_summary.hpp
    schur_complement.hpp
    simd_lanes.hpp
    working_set_kkt.hpp)

# The Schur complements' tiles and the dense product run as AVX-512, AVX2 or
# SSE2 clones (simd_clones.hpp) with a separate multiply and add on every
# CPU: no contraction into fused multiply-adds, so every clone gives the
# same bits. Their own translation units, outside the unity batches, so the
# flag reaches nothing else.
set_source_files_properties(schur_complement.cpp dense_product.cpp coupled_schur.cpp TARGET_DIRECTORY hps_engine PROPERTIES
  COMPILE_OPTIONS -ffp-contract=off SKIP_UNITY_BUILD_INCLUSION ON)
