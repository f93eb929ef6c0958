# One library for the whole engine; each folder adds its own sources and
# headers to it (one concept per file, see docs/README.md, "Code
# conventions").
add_library(hps_engine STATIC)
add_library(hps::engine ALIAS hps_engine)
set_target_properties(hps_engine PROPERTIES EXPORT_NAME engine POSITION_INDEPENDENT_CODE ON)
target_compile_features(hps_engine PUBLIC cxx_std_20)
target_sources(hps_engine PRIVATE version.cpp log.cpp
  PUBLIC FILE_SET HEADERS BASE_DIRS ${PROJECT_SOURCE_DIR}/engine FILES version.hpp log.hpp)
target_include_directories(hps_engine PUBLIC $<BUILD_INTERFACE:${HPS_BUILD_INCLUDE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(hps_engine
  PUBLIC Eigen3::Eigen NLopt::nlopt_cxx TBB::tbb spdlog::spdlog Boost::headers
         tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json
  PRIVATE hps_warnings)
target_compile_definitions(hps_engine PUBLIC HPS_VERSION="${PROJECT_VERSION}")

foreach(module IN ITEMS spectral chaos mpc uq io)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
