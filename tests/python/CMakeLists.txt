# The Python module's tests (pytest) and the example notebook, run by
# Debian's interpreter on the module in the build tree. Each test file is a
# ctest of its own, with a pytest temporary folder of its own.
set(hps_python_environment
  "PYTHONPATH=${HPS_PYTHON_DIR}" "HPS_BINARY=$<TARGET_FILE:hps>" "HPS_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  "PYTHONDONTWRITEBYTECODE=1")
foreach(name IN ITEMS scenario run netcdf interrupt openturns_oracle risk risk_interrupt event_integration)
  add_test(NAME python.${name}
    COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider --basetemp=${CMAKE_CURRENT_BINARY_DIR}/pytest_${name}
      ${CMAKE_CURRENT_SOURCE_DIR}/test_${name}.py)
  set_tests_properties(python.${name} PROPERTIES ENVIRONMENT "${hps_python_environment}" TIMEOUT 900)
endforeach()
add_test(NAME python.notebook
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/run_notebook.py ${PROJECT_SOURCE_DIR}/examples/cstr_study.ipynb)
set_tests_properties(python.notebook PROPERTIES ENVIRONMENT "${hps_python_environment}" TIMEOUT 900)
