target_sources(hps_engine PRIVATE lgl.cpp barycentric.cpp
  PUBLIC FILE_SET HEADERS BASE_DIRS ${PROJECT_SOURCE_DIR}/engine FILES lgl.hpp barycentric.hpp time_map.hpp)
