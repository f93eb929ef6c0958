# What a finished study's result and surrogate tell: quantiles, probabilities, comparisons.
target_sources(hps_engine PRIVATE
    surrogate_analysis.cpp order_statistics.cpp moment_comparison.cpp gpc_error_summary.cpp
  PUBLIC FILE_SET HEADERS BASE_DIRS ${PROJECT_SOURCE_DIR}/engine FILES
    surrogate_analysis.hpp order_statistics.hpp moment_comparison.hpp gpc_error_summary.hpp)
