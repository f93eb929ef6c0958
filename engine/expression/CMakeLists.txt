target_sources(hps_engine PRIVATE
    expression.cpp expression_program.cpp
  PUBLIC FILE_SET HEADERS BASE_DIRS ${PROJECT_SOURCE_DIR}/engine FILES
    expression.hpp expression_program.hpp second_order_scalar.hpp)
