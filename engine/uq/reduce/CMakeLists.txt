# The moments of a study's samples, block by block, and the finished result.
target_sources(hps_engine PRIVATE
    streaming_moments.cpp block_state.cpp block_tree.cpp mc_reducer.cpp gpc_reducer.cpp
  PUBLIC FILE_SET HEADERS BASE_DIRS ${PROJECT_SOURCE_DIR}/engine FILES
    streaming_moments.hpp block_state.hpp block_tree.hpp mc_reducer.hpp gpc_reducer.hpp)
