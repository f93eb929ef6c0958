# The installed package as a user meets it: installs the build tree into a
# scratch prefix, checks what was installed, builds examples/ (a program of
# its own with the whole command line and a model of its own) against it,
# runs a gPC study with that program and compares its moments with the
# installed hps program on the same plant written as equations. Run by ctest
# (see CMakeLists.txt).
set(work "${BUILD_DIR}/package-test")
set(prefix "${work}/prefix")
set(example_build "${work}/example")
file(REMOVE_RECURSE "${work}")

function(run_or_fail what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}\n${err}")
  endif()
  set(last_output "${out}" PARENT_SCOPE)
endfunction()

run_or_fail("cmake --install" "${CMAKE_COMMAND}" --install "${BUILD_DIR}" --prefix "${prefix}")

# Every installed library resolves every symbol it uses (ldd -r reports
# missing libraries as "not found" and unresolved symbols as "undefined symbol").
file(GLOB libraries "${prefix}/lib*/libhps_*.so" "${prefix}/lib*/*/libhps_*.so")
list(LENGTH libraries library_count)
if(NOT library_count EQUAL 3)
  message(FATAL_ERROR "expected libhps_engine, libhps_models and libhps_cli in ${prefix}, found: ${libraries}")
endif()
foreach(library IN LISTS libraries "${prefix}/bin/hps")
  run_or_fail("ldd -r ${library}" ldd -r "${library}")
  if(last_output MATCHES "not found|undefined symbol")
    message(FATAL_ERROR "ldd -r ${library}:\n${last_output}")
  endif()
endforeach()

# The public headers are <hps/...> and none includes NLopt's or toml++'s.
if(NOT EXISTS "${prefix}/include/hps/mpc/model.hpp" OR NOT EXISTS "${prefix}/include/hps/cli.hpp"
   OR NOT EXISTS "${prefix}/include/hps/models/registry.hpp")
  message(FATAL_ERROR "the headers are not installed as <hps/...> under ${prefix}/include")
endif()
file(GLOB_RECURSE headers "${prefix}/include/hps/*.hpp")
foreach(header IN LISTS headers)
  file(STRINGS "${header}" leaks REGEX "#include [<\"](nlopt|toml\\+\\+|oneapi/tbb|tbb/)")
  if(leaks)
    message(FATAL_ERROR "${header} includes a private dependency: ${leaks}")
  endif()
endforeach()

run_or_fail("configuring examples/" "${CMAKE_COMMAND}" -S "${SOURCE_DIR}/examples" -B "${example_build}"
            "-DCMAKE_PREFIX_PATH=${prefix}" -DCMAKE_BUILD_TYPE=Release)
run_or_fail("building examples/" "${CMAKE_COMMAND}" --build "${example_build}")

run_or_fail("arm_hps models" "${example_build}/arm_hps" models)
if(NOT last_output MATCHES "arm_joint" OR NOT last_output MATCHES "cstr")
  message(FATAL_ERROR "arm_hps models lists neither its own model nor the built-in ones:\n${last_output}")
endif()
run_or_fail("arm_hps run (the compiled example model)" "${example_build}/arm_hps" run
            "${SOURCE_DIR}/examples/arm_joint.toml" --threads 2 --no-progress --out "${work}/compiled")
run_or_fail("hps run (the example as equations)" "${prefix}/bin/hps" run
            "${SOURCE_DIR}/examples/arm_joint_equations.toml" --threads 2 --no-progress --out "${work}/equations")
run_or_fail("comparing the two studies' moments" "${PYTHON}" "${SOURCE_DIR}/tests/package/compare_moments.py"
            "${work}/compiled/moments.csv" "${work}/equations/moments.csv")
