# One library for the whole engine; each folder adds its own sources and
# headers to it (one concept per file, see docs/README.md, "Code
# conventions"). Shared, so that a program built against the installed
# package links only what the public headers use: NLopt, oneTBB and toml++
# are the library's own business (their headers are not installed).
add_library(hps_engine SHARED)
add_library(hps::engine ALIAS hps_engine)
set_target_properties(hps_engine PROPERTIES EXPORT_NAME engine OUTPUT_NAME hps_engine
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR} INSTALL_RPATH "$ORIGIN")
target_compile_features(hps_engine PUBLIC cxx_std_20)
target_sources(hps_engine PRIVATE version.cpp log.cpp formatted.cpp huge_page_buffer.cpp simd_clones.hpp
  PUBLIC FILE_SET HEADERS BASE_DIRS ${PROJECT_SOURCE_DIR}/engine FILES version.hpp log.hpp formatted.hpp invalid_setting.hpp huge_page_buffer.hpp)
target_include_directories(hps_engine PUBLIC $<BUILD_INTERFACE:${HPS_BUILD_INCLUDE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(hps_engine
  PUBLIC Eigen3::Eigen spdlog::spdlog Boost::headers nlohmann_json::nlohmann_json
  PRIVATE NLopt::nlopt_cxx TBB::tbb tomlplusplus::tomlplusplus $<BUILD_INTERFACE:hps_warnings>
    $<BUILD_INTERFACE:hps_local_binding>)
target_compile_definitions(hps_engine PUBLIC HPS_VERSION="${PROJECT_VERSION}")

foreach(module IN ITEMS spectral chaos qp expression mpc uq io)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
