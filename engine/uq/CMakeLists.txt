# engine/uq: the study (run.hpp) on top of its rooms.
target_sources(hps_engine PRIVATE
    run.cpp
  PUBLIC FILE_SET HEADERS BASE_DIRS ${PROJECT_SOURCE_DIR}/engine FILES
    run.hpp)

# oneTBB destroys a finished task and then casts `this` to its derived type
# to deallocate it (e.g. graph_task::destruct_and_deallocate in
# oneapi/tbb/detail/_flow_graph_impl.h): UBSan's vptr check stops there,
# inside TBB's own headers. The files that instantiate TBB's flow graph or
# parallel_for set this option.
set_source_files_properties(run.cpp TARGET_DIRECTORY hps_engine PROPERTIES COMPILE_OPTIONS -fno-sanitize=vptr)

add_subdirectory(study)
add_subdirectory(reduce)
add_subdirectory(distribution)
add_subdirectory(methods)
add_subdirectory(analysis)
add_subdirectory(reliability)
