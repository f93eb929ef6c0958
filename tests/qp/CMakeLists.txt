# The active-set enumeration reference, shared with the SQP tests in ../.
add_library(hps_test_reference_qp STATIC reference_qp.cpp)
target_link_libraries(hps_test_reference_qp PUBLIC hps::engine PRIVATE hps_warnings)
target_include_directories(hps_test_reference_qp PUBLIC ${PROJECT_SOURCE_DIR})

hps_add_test(test_qp
  test_active_set.cpp
  test_closed_form.cpp
  test_coupled_schur.cpp
  test_dense_product.cpp
  test_random.cpp
  test_schur_complement.cpp
  test_status.cpp
  test_structure.cpp
  test_warm_start.cpp)
target_link_libraries(test_qp PRIVATE hps_test_reference_qp)

# Separate executable: it replaces malloc for the whole process.
hps_add_test(test_qp_allocation test_allocation.cpp)
