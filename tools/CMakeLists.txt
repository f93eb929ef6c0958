# The hps command-line program: a thin layer over the library. Its body is
# the hps_cli library (hps::cli::main in <hps/cli.hpp>), so that a program of
# its own can run every command on models it registers (examples/).
add_library(hps_cli SHARED
  hps/cli.cpp hps/cli_common.cpp hps/command_simulate.cpp hps/command_check.cpp hps/command_models.cpp
  hps/command_run.cpp hps/run_arguments.cpp hps/option_checks.cpp hps/progress_bar.cpp hps/command_compare.cpp hps/command_converge.cpp
  hps/command_merge.cpp hps/study_files.cpp hps/command_risk.cpp hps/study_outputs.cpp hps/named_options.cpp
  hps/risk_arguments.cpp hps/event_risks.cpp hps/risk_merge.cpp hps/interrupt_stop.cpp)
add_library(hps::cli ALIAS hps_cli)
set_target_properties(hps_cli PROPERTIES EXPORT_NAME cli
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR} INSTALL_RPATH "$ORIGIN")
target_sources(hps_cli PUBLIC FILE_SET HEADERS BASE_DIRS ${PROJECT_SOURCE_DIR}/tools/hps FILES hps/cli.hpp)
target_include_directories(hps_cli PRIVATE ${PROJECT_SOURCE_DIR})
# The plotting script: the source tree's while it exists (a build tree), else
# the installed copy.
target_compile_definitions(hps_cli PRIVATE HPS_PLOT_SCRIPT="${PROJECT_SOURCE_DIR}/tools/plot.py"
  HPS_INSTALLED_PLOT_SCRIPT="${CMAKE_INSTALL_FULL_DATADIR}/hps/plot.py")
target_link_libraries(hps_cli PUBLIC hps::engine PRIVATE CLI11::CLI11 $<BUILD_INTERFACE:hps_warnings>)

add_executable(hps hps/main.cpp)
target_link_libraries(hps PRIVATE hps_cli hps::models hps_warnings)
if(HPS_MPI_FOUND)
  add_subdirectory(hps_mpi)
  target_link_libraries(hps PRIVATE hps_mpi)
  target_include_directories(hps PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(hps PRIVATE HPS_WITH_MPI)
endif()
set_target_properties(hps PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS hps RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES plot.py DESTINATION ${CMAKE_INSTALL_DATADIR}/hps)

# The Python module (tools/python/): AUTO builds it where pybind11 and
# Debian's interpreter (/usr/bin/python3, which has numpy and xarray; not a
# pyenv one on PATH) are found.
set(HPS_BUILD_PYTHON AUTO CACHE STRING "Build the Python module: AUTO, ON or OFF")
set_property(CACHE HPS_BUILD_PYTHON PROPERTY STRINGS AUTO ON OFF)
set(HPS_PYTHON_BUILT OFF)
if(NOT HPS_BUILD_PYTHON STREQUAL "OFF" AND TARGET hps_models)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter of the hps module")
  set(PYTHON_EXECUTABLE ${Python_EXECUTABLE} CACHE FILEPATH "Python interpreter of the hps module (pybind11)")
  if(HPS_BUILD_PYTHON STREQUAL "ON")
    find_package(pybind11 CONFIG REQUIRED)
  else()
    find_package(pybind11 CONFIG QUIET)
  endif()
  if(pybind11_FOUND)
    add_subdirectory(python)
    set(HPS_PYTHON_BUILT ON)
    message(STATUS "hps: Python module built (${PYTHON_EXECUTABLE}) into ${HPS_PYTHON_DIR}")
  endif()
endif()
if(NOT HPS_PYTHON_BUILT)
  message(STATUS "hps: Python module not built (HPS_BUILD_PYTHON=${HPS_BUILD_PYTHON}; no pybind11 or not asked for)")
endif()
set(HPS_PYTHON_BUILT ${HPS_PYTHON_BUILT} PARENT_SCOPE)
set(HPS_PYTHON_DIR ${HPS_PYTHON_DIR} PARENT_SCOPE)
