hps_add_test(test_io test_scenario_file.cpp test_fuzz_scenarios.cpp)
# Equation models: the expression language, the [model] reader, and the
# paper's CSTR and the cart–pole as equations against the compiled models.
hps_add_test(test_equations test_expression_parser.cpp test_equation_model_file.cpp test_equation_cstr.cpp
  test_equation_cart_pole.cpp)
# Each file keeps its own helpers (error_of, compiled(), equations()) in an
# anonymous namespace; a unity batch would put them in one translation unit.
set_target_properties(test_equations PROPERTIES UNITY_BUILD OFF)
# [[events]] in scenario files.
hps_add_test(test_io_events test_event_reader.cpp)
# The NetCDF writer, read back with the C API.
hps_add_test(test_netcdf_file test_netcdf_file.cpp)
target_include_directories(test_netcdf_file SYSTEM PRIVATE ${HPS_NETCDF_INCLUDE_DIR})
target_link_libraries(test_netcdf_file PRIVATE ${HPS_NETCDF_LIBRARY})
