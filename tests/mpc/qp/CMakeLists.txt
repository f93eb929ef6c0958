hps_add_test(test_qp
  reference_qp.cpp
  test_random.cpp
  test_structure.cpp)
