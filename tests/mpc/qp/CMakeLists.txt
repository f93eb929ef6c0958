hps_add_test(test_qp
  reference_qp.cpp
  test_closed_form.cpp
  test_random.cpp
  test_status.cpp
  test_structure.cpp
  test_warm_start.cpp)

# Separate executable: it replaces malloc for the whole process.
hps_add_test(test_qp_allocation test_allocation.cpp)
