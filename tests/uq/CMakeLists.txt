hps_add_test(test_uq test_gpc_error.cpp test_streaming_moments.cpp test_block_reduction.cpp test_sample_plan.cpp test_run.cpp test_gpc_vs_mc.cpp
  test_surrogate_analysis.cpp test_validation.cpp)
