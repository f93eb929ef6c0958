# `hps_benchmarks` builds every benchmark (bench/run_benchmarks.sh uses it).
add_custom_target(hps_benchmarks)

# hps_add_bench(NAME source...): one Google Benchmark executable.
function(hps_add_bench name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE hps::engine NLopt::nlopt_cxx TBB::tbb tomlplusplus::tomlplusplus
                                        benchmark::benchmark hps_warnings)
  if(TARGET hps_models)
    target_link_libraries(${name} PRIVATE hps::models)
  endif()
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE HPS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(hps_benchmarks ${name})
endfunction()

# The MPC engine's cost at four scales, each per solver backend where a solver
# runs (bench_support.hpp lists the backends):
hps_add_bench(bench_nlp bench_nlp.cpp)                  # one NLP function evaluation
hps_add_bench(bench_mpc_solve bench_mpc_solve.cpp)      # one MPC solve, cold and warm
hps_add_bench(bench_closed_loop bench_closed_loop.cpp)  # one nominal closed loop
hps_add_bench(bench_study bench_study.cpp)              # whole studies at 1 and 2 threads
# A plant read from equations against the same plant compiled (CSTR, SQP).
hps_add_bench(bench_equation_model bench_equation_model.cpp)
# The SQP's QP subproblem on its own (CSTR- and Van der Pol-shaped QPs).
hps_add_bench(bench_qp bench_qp.cpp)
# The gPC surrogate's quantiles, bound risk and sizing (100,000 samples).
hps_add_bench(bench_surrogate bench_surrogate.cpp)
hps_add_bench(bench_gpc_finish bench_gpc_finish.cpp)
# Closed-loop time against the LGL nodes N and the states nx (a chain of m
# oscillators, bench/oscillator_chain.hpp), with the fitted exponents.
hps_add_bench(bench_cost_growth bench_cost_growth.cpp)
# The block reduction's merge tree and its checkpoints.
hps_add_bench(bench_block_reduction bench_block_reduction.cpp)
