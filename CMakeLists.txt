cmake_minimum_required(VERSION 3.25)
project(hps VERSION 0.1.0 DESCRIPTION "Uncertainty quantification of nonlinear MPC by the hybrid pseudo-spectral method" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(HPS_BUILD_TESTS "Build the GoogleTest suites" ON)
option(HPS_BUILD_BENCH "Build the Google Benchmark targets" ON)
option(HPS_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
# MPI ranks for `hps run` (Open MPI, Debian's libopenmpi-dev): AUTO builds
# them where MPI is found, ON requires it, OFF never looks.
set(HPS_WITH_MPI AUTO CACHE STRING "Build MPI ranks into the hps program: AUTO, ON or OFF")
set_property(CACHE HPS_WITH_MPI PROPERTY STRINGS AUTO ON OFF)

# Every dependency is a Debian package (tools/setup.sh installs them).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
# Debian ships two NLopt configs (C and C++ API); we need the C++ one.
find_package(NLopt 2.7 REQUIRED CONFIG
  HINTS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/nlopt_cxx)
find_package(TBB REQUIRED)
find_package(spdlog REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
# NetCDF-4 for large results (libnetcdf-dev). Found by name: Debian's
# netCDFConfig.cmake links static archives (libpthread.a, libdl.a) into
# whatever uses it, which a shared library must not take.
find_path(HPS_NETCDF_INCLUDE_DIR netcdf.h REQUIRED)
find_library(HPS_NETCDF_LIBRARY netcdf REQUIRED)
# The MPI C API, called from C++: FindMPI's CXX component (its C component
# needs the C language, which this project does not enable) without the
# long-removed C++ bindings.
set(MPI_CXX_SKIP_MPICXX ON)
if(HPS_WITH_MPI STREQUAL "ON")
  find_package(MPI REQUIRED COMPONENTS CXX)
elseif(HPS_WITH_MPI STREQUAL "AUTO")
  find_package(MPI COMPONENTS CXX)
elseif(NOT HPS_WITH_MPI STREQUAL "OFF")
  message(FATAL_ERROR "HPS_WITH_MPI: expected AUTO, ON or OFF, got '${HPS_WITH_MPI}'")
endif()
set(HPS_MPI_FOUND ${MPI_CXX_FOUND})
if(HPS_MPI_FOUND)
  message(STATUS "hps: MPI ranks built (${MPIEXEC_EXECUTABLE})")
else()
  message(STATUS "hps: MPI ranks not built (HPS_WITH_MPI=${HPS_WITH_MPI}; no MPI found or not asked for)")
endif()

include(GNUInstallDirs)

# Warnings for our own targets only (dependencies come in as SYSTEM includes).
add_library(hps_warnings INTERFACE)
target_compile_options(hps_warnings INTERFACE -Wall -Wextra -Wpedantic
  $<$<BOOL:${HPS_WARNINGS_AS_ERRORS}>:-Werror>
  # GCC 12 reports -Wrestrict false positives inside std::string's own
  # operator+ / insert at -O2 (GCC PR 105651, fixed in 13).
  $<$<AND:$<CXX_COMPILER_ID:GNU>,$<VERSION_LESS:$<CXX_COMPILER_VERSION>,13>>:-Wno-restrict>)

# Our shared libraries call their own functions directly. -fPIC lets every
# call between a library's functions be interposed, which stops GCC from
# inlining them and sends each call through the PLT; nobody interposes them.
add_library(hps_local_binding INTERFACE)
target_compile_options(hps_local_binding INTERFACE $<$<CXX_COMPILER_ID:GNU>:-fno-semantic-interposition>)
target_link_options(hps_local_binding INTERFACE $<$<CXX_COMPILER_ID:GNU>:-Wl,-Bsymbolic-functions>)

# Public headers are included as <hps/...>, the names an installed tree has
# (include/hps/mpc/model.hpp, include/hps/models/registry.hpp,
# include/hps/cli.hpp). The build tree gets the same names from a folder of
# symbolic links to the engine's modules, the models and the CLI's header.
set(HPS_BUILD_INCLUDE_DIR ${PROJECT_BINARY_DIR}/include)
file(REMOVE_RECURSE ${HPS_BUILD_INCLUDE_DIR})
file(MAKE_DIRECTORY ${HPS_BUILD_INCLUDE_DIR}/hps)
file(GLOB hps_engine_entries RELATIVE ${PROJECT_SOURCE_DIR}/engine ${PROJECT_SOURCE_DIR}/engine/*)
list(REMOVE_ITEM hps_engine_entries CMakeLists.txt)
foreach(entry IN LISTS hps_engine_entries)
  file(CREATE_LINK ${PROJECT_SOURCE_DIR}/engine/${entry} ${HPS_BUILD_INCLUDE_DIR}/hps/${entry} SYMBOLIC)
endforeach()
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/models ${HPS_BUILD_INCLUDE_DIR}/hps/models SYMBOLIC)
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/tools/hps/cli.hpp ${HPS_BUILD_INCLUDE_DIR}/hps/cli.hpp SYMBOLIC)

add_subdirectory(engine)
if(EXISTS ${PROJECT_SOURCE_DIR}/models/registry.cpp)
  add_subdirectory(models)
endif()
add_subdirectory(tools)

if(HPS_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(HPS_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

# Installation: headers, libraries, the hps program and a CMake package
# (find_package(hps) gives hps::engine, hps::models and hps::cli).
include(CMakePackageConfigHelpers)
set(hps_installed_targets hps_engine hps_cli)
if(TARGET hps_models)
  list(APPEND hps_installed_targets hps_models)
endif()
install(TARGETS ${hps_installed_targets} EXPORT hpsTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  FILE_SET HEADERS DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/hps)
install(EXPORT hpsTargets NAMESPACE hps:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hps)
configure_package_config_file(cmake/hpsConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/hpsConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hps)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/hpsConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/hpsConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/hpsConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hps)
