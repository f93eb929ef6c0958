hps_add_test(test_mpc test_terminal.cpp test_transcription.cpp test_closed_loop.cpp test_lagrangian_hessian.cpp
  test_sqp_parts.cpp test_sqp_backend.cpp test_validation.cpp test_time_grid.cpp test_plant_watch.cpp)
target_link_libraries(test_mpc PRIVATE hps_test_reference_qp)
# Whole gPC studies with both solvers (engine/uq, engine/io).
hps_add_test(test_sqp_moments test_sqp_moments.cpp)
# Separate executable: it replaces malloc for the whole process.
hps_add_test(test_sqp_allocation test_sqp_allocation.cpp)
# The cart–pole model against closed forms, and its shipped MPC design.
hps_add_test(test_cart_pole test_cart_pole.cpp)
