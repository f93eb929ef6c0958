# The built-in plant models and the registry that names them.
add_library(hps_models SHARED)
add_library(hps::models ALIAS hps_models)
set_target_properties(hps_models PROPERTIES EXPORT_NAME models
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR} INSTALL_RPATH "$ORIGIN")
target_link_libraries(hps_models PUBLIC hps::engine
  PRIVATE $<BUILD_INTERFACE:hps_warnings> $<BUILD_INTERFACE:hps_local_binding>)
target_sources(hps_models PRIVATE registry.cpp
  PUBLIC FILE_SET HEADERS BASE_DIRS ${PROJECT_SOURCE_DIR} FILES registry.hpp cstr.hpp van_der_pol.hpp cart_pole.hpp
  chain_oscillator.hpp oscillator_chain.hpp long_oscillator_chain.hpp)
