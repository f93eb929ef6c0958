include(GoogleTest)

# hps_add_test(NAME source...): one GoogleTest executable, each TEST a ctest.
function(hps_add_test name)
  add_executable(${name} ${ARGN})
  # Tests read the engine's internal headers too (the SQP, SLSQP and TOML
  # parts), so they link what those use.
  target_link_libraries(${name} PRIVATE hps::engine NLopt::nlopt_cxx TBB::tbb tomlplusplus::tomlplusplus
                                        GTest::gtest_main GTest::gmock hps_warnings)
  if(TARGET hps_models)
    target_link_libraries(${name} PRIVATE hps::models)
  endif()
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE HPS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

foreach(module IN ITEMS spectral chaos qp expression mpc uq io models tools package)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()

if(HPS_PYTHON_BUILT)
  add_subdirectory(python)
endif()
