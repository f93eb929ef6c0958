# Probabilities of closed-loop events: events, limit states, estimators.
target_sources(hps_engine PRIVATE
    binomial_interval.cpp standard_normal_space.cpp closed_loop_limit_state.cpp
    monte_carlo_risk.cpp subset_simulation.cpp subset_level_size.cpp subset_proposal.cpp delayed_acceptance.cpp subset_genealogy.cpp surrogate_limit_state.cpp importance_sampling.cpp risk_study.cpp
    risk_journal.cpp risk_checkpoint.cpp batch_spread.cpp risk_shard.cpp pareto_tail.cpp shared_batch.cpp event_loops.cpp
  PUBLIC FILE_SET HEADERS BASE_DIRS ${PROJECT_SOURCE_DIR}/engine FILES
    binomial_interval.hpp standard_normal_space.hpp limit_state.hpp closed_loop_limit_state.hpp
    risk_estimate.hpp monte_carlo_risk.hpp subset_simulation.hpp subset_level_size.hpp subset_proposal.hpp delayed_acceptance.hpp subset_genealogy.hpp surrogate_limit_state.hpp importance_sampling.hpp
    risk_study.hpp risk_journal.hpp risk_checkpoint.hpp batch_spread.hpp risk_shard.hpp pareto_tail.hpp shared_batch.hpp event_loops.hpp)
# closed_loop_limit_state.cpp instantiates TBB's parallel_for (see ../CMakeLists.txt).
set_source_files_properties(closed_loop_limit_state.cpp TARGET_DIRECTORY hps_engine PROPERTIES COMPILE_OPTIONS -fno-sanitize=vptr)
