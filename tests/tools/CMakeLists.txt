# tools/plot.py (needs Debian's python3-matplotlib) and bench/pool_references.py against tiny synthetic output folders.
# Pure Python, so only in the unsanitized builds: a sanitizer has nothing to check there.
if(NOT CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  add_test(NAME plot.figures COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_plot.py)
  add_test(NAME bench.pool_references COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_pool_references.py)
endif()

# End-to-end runs of the hps program.
hps_add_test(test_cli test_cli.cpp)
target_compile_definitions(test_cli PRIVATE HPS_BINARY="$<TARGET_FILE:hps>")
add_dependencies(test_cli hps)

# hps::cli::main called as a library, with a registry of the test's own, and
# the program's parts (progress report).
hps_add_test(test_cli_library test_cli_library.cpp test_progress_bar.cpp)
target_link_libraries(test_cli_library PRIVATE hps_cli)

# `mpirun -np 2|3 hps run ...` against one run (skipped, saying so, where CMake
# found no MPI).
hps_add_test(test_mpi test_mpi.cpp)
target_compile_definitions(test_mpi PRIVATE HPS_BINARY="$<TARGET_FILE:hps>" HPS_MPIEXEC="${MPIEXEC_EXECUTABLE}"
  $<$<BOOL:${HPS_MPI_FOUND}>:HPS_MPI_FOUND>)
add_dependencies(test_mpi hps)

# Kills, write failures, a full disk (a file size limit), two studies in one
# folder and inputs that are devices, done to the hps program.
hps_add_test(test_fault_injection test_fault_injection.cpp)
target_compile_definitions(test_fault_injection PRIVATE HPS_BINARY="$<TARGET_FILE:hps>")
add_dependencies(test_fault_injection hps)
# `hps risk` end to end.
hps_add_test(test_cli_risk test_cli_risk.cpp)
target_compile_definitions(test_cli_risk PRIVATE HPS_BINARY="$<TARGET_FILE:hps>")
add_dependencies(test_cli_risk hps)
