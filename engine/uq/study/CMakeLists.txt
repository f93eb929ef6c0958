# The study's settings, plans, samples and results.
target_sources(hps_engine PRIVATE
    scenario.cpp event.cpp event_between_instants.cpp run_options.cpp validate_run_options.cpp sample_plan.cpp run_sample.cpp
    result.cpp run_summary.cpp noise_floor.cpp threads_used.cpp memory_budget.cpp bounded_file.cpp
  PUBLIC FILE_SET HEADERS BASE_DIRS ${PROJECT_SOURCE_DIR}/engine FILES
    scenario.hpp event.hpp event_between_instants.hpp run_options.hpp run_observer.hpp validate_run_options.hpp sample_plan.hpp
    sample_result.hpp run_sample.hpp result.hpp run_summary.hpp noise_floor.hpp threads_used.hpp
    memory_budget.hpp bounded_file.hpp)
