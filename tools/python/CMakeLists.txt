# The Python module: the _hps extension (pybind11) and the pure-Python hps
# package, put together in <build>/python so that PYTHONPATH=<build>/python
# imports it.
pybind11_add_module(_hps NO_EXTRAS module.cpp scenario_binding.cpp result_binding.cpp run_binding.cpp
  risk_binding.cpp interruptible.cpp)
target_include_directories(_hps PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(_hps PRIVATE hps_cli hps::models hps::engine CLI11::CLI11 tomlplusplus::tomlplusplus hps_warnings)
set(HPS_PYTHON_DIR ${PROJECT_BINARY_DIR}/python)
set_target_properties(_hps PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${HPS_PYTHON_DIR}/hps)
set(hps_python_sources __init__.py _errors.py _scenario.py _datasets.py _study.py _risk.py)
set(hps_python_copies)
foreach(file IN LISTS hps_python_sources)
  add_custom_command(OUTPUT ${HPS_PYTHON_DIR}/hps/${file}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/hps/${file} ${HPS_PYTHON_DIR}/hps/${file}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/hps/${file})
  list(APPEND hps_python_copies ${HPS_PYTHON_DIR}/hps/${file})
endforeach()
add_custom_target(hps_python_package ALL DEPENDS ${hps_python_copies})
add_dependencies(_hps hps_python_package)
set(HPS_PYTHON_DIR ${HPS_PYTHON_DIR} PARENT_SCOPE)
