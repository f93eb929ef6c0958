target_sources(hps_engine PRIVATE
    noise_floor.cpp
    run_options.cpp scenario.cpp validate_run_options.cpp sample_plan.cpp streaming_moments.cpp result.cpp
    gpc_error_summary.cpp
    adaptive_gpc.cpp run_sample.cpp kink_detection.cpp kink_gpc.cpp regression_gpc.cpp sparse_fit.cpp control_variate_mc.cpp
    # The closed loops of the one-process gPC studies (internal).
    batch_study.cpp batch_study.hpp
    binary_codec.cpp block_state.cpp block_tree.cpp block_order.cpp study_state.cpp bounded_file.cpp memory_budget.cpp threads_used.cpp
    run_summary.cpp mc_reducer.cpp gpc_reducer.cpp run.cpp surrogate_analysis.cpp order_statistics.cpp moment_comparison.cpp
  PUBLIC FILE_SET HEADERS BASE_DIRS ${PROJECT_SOURCE_DIR}/engine FILES
    noise_floor.hpp
    gpc_error_summary.hpp
    adaptive_gpc.hpp run_sample.hpp kink_detection.hpp kink_gpc.hpp regression_gpc.hpp sparse_fit.hpp control_variate_mc.hpp
    run_options.hpp scenario.hpp validate_run_options.hpp sample_plan.hpp sample_result.hpp streaming_moments.hpp
    binary_codec.hpp block_state.hpp block_tree.hpp block_order.hpp block_exchange.hpp study_state.hpp bounded_file.hpp memory_budget.hpp threads_used.hpp
    result.hpp run_summary.hpp mc_reducer.hpp gpc_reducer.hpp run_observer.hpp run.hpp surrogate_analysis.hpp order_statistics.hpp moment_comparison.hpp)

# oneTBB destroys a finished task and then casts `this` to its derived type
# to deallocate it (e.g. graph_task::destruct_and_deallocate in
# oneapi/tbb/detail/_flow_graph_impl.h): UBSan's vptr check stops there,
# inside TBB's own headers. run.cpp (the flow graph) and batch_study.cpp
# (parallel_for) instantiate them.
set_source_files_properties(run.cpp TARGET_DIRECTORY hps_engine PROPERTIES COMPILE_OPTIONS -fno-sanitize=vptr)
set_source_files_properties(batch_study.cpp TARGET_DIRECTORY hps_engine PROPERTIES COMPILE_OPTIONS -fno-sanitize=vptr)
add_subdirectory(reliability)
