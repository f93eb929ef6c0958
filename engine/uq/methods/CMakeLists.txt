# The study methods that choose their closed loops or refit them.
target_sources(hps_engine PRIVATE
    adaptive_gpc.cpp kink_detection.cpp kink_gpc.cpp kink_regression.cpp regression_gpc.cpp sparse_fit.cpp control_variate_mc.cpp sobol_mc.cpp stratified_control_variate.cpp stratified_moments.cpp cross_fitted_strata.cpp
    # The closed loops of the one-process gPC studies (internal: includes oneTBB).
    batch_study.cpp batch_study.hpp slab_split.cpp slab_split.hpp
  PUBLIC FILE_SET HEADERS BASE_DIRS ${PROJECT_SOURCE_DIR}/engine FILES
    adaptive_gpc.hpp kink_detection.hpp kink_gpc.hpp kink_regression.hpp regression_gpc.hpp sparse_fit.hpp control_variate_mc.hpp sobol_mc.hpp stratified_control_variate.hpp stratified_moments.hpp cross_fitted_strata.hpp)
# batch_study.cpp instantiates TBB's parallel_for (see ../CMakeLists.txt).
set_source_files_properties(batch_study.cpp TARGET_DIRECTORY hps_engine PROPERTIES COMPILE_OPTIONS -fno-sanitize=vptr)
