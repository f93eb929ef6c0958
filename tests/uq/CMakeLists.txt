hps_add_test(test_uq test_gpc_error.cpp test_streaming_moments.cpp test_block_reduction.cpp test_sample_plan.cpp test_run.cpp test_gpc_vs_mc.cpp
  test_surrogate_analysis.cpp test_order_statistics.cpp test_validation.cpp test_run_distributed.cpp test_run_stop.cpp)
hps_add_test(test_uq_adaptive_gpc test_adaptive_gpc.cpp)
hps_add_test(test_uq_kinks test_kink_detection.cpp)
hps_add_test(test_uq_kink_regression test_kink_regression.cpp)
hps_add_test(test_uq_regression_gpc test_regression_gpc.cpp)
hps_add_test(test_uq_sparse_fit test_sparse_fit.cpp)
hps_add_test(test_uq_stratified_control_variate test_stratified_control_variate.cpp test_stratified_moments.cpp
             test_cross_fitted_strata.cpp)
hps_add_test(test_uq_sobol_mc test_sobol_mc.cpp)
hps_add_test(test_uq_reliability reliability/test_binomial_interval.cpp reliability/test_estimators.cpp reliability/test_pareto_tail.cpp
  reliability/test_risk_journal.cpp reliability/test_risk_shard.cpp
  test_event.cpp reliability/test_closed_loop_risk.cpp reliability/test_subset_genealogy.cpp reliability/test_delayed_acceptance.cpp
  reliability/test_subset_level_size.cpp reliability/test_shared_monte_carlo.cpp reliability/test_risk_stop.cpp)
# Each reliability test file keeps its own helpers in an anonymous namespace.
set_target_properties(test_uq_reliability PROPERTIES UNITY_BUILD OFF)
