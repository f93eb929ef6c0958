hps_add_test(test_spectral test_lgl.cpp test_barycentric.cpp)
