# hps_add_bench(NAME source...): one Google Benchmark executable.
function(hps_add_bench name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE hps::engine benchmark::benchmark hps_warnings)
  if(TARGET hps_models)
    target_link_libraries(${name} PRIVATE hps::models)
  endif()
  target_compile_definitions(${name} PRIVATE HPS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()
