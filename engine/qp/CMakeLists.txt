target_sources(hps_engine PRIVATE
    active_set_solver.cpp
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
    block_kernels.hpp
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
    working_set_kkt.hpp)
