# The hps command-line program: a thin layer over the library.
add_executable(hps
  hps/main.cpp hps/cli_common.cpp hps/command_simulate.cpp hps/command_check.cpp hps/command_models.cpp
  hps/command_run.cpp hps/run_arguments.cpp hps/option_checks.cpp hps/command_compare.cpp hps/command_converge.cpp)
target_compile_definitions(hps PRIVATE HPS_PLOT_SCRIPT="${PROJECT_SOURCE_DIR}/tools/plot.py")
target_link_libraries(hps PRIVATE hps::engine hps::models CLI11::CLI11 hps_warnings)
install(TARGETS hps RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
