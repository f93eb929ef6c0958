# A study spread over processes and time: block order, exchange, checkpoints and shards.
target_sources(hps_engine PRIVATE
    block_order.cpp study_state.cpp binary_codec.cpp
  PUBLIC FILE_SET HEADERS BASE_DIRS ${PROJECT_SOURCE_DIR}/engine FILES
    block_order.hpp block_exchange.hpp study_state.hpp binary_codec.hpp)
