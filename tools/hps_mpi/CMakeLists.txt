# The hps program's MPI ranks (docs/distributed.md, "MPI ranks"): uq::BlockExchange and
# hps risk's batch spread over Open MPI, and the session that initializes it. Only the program links it;
# the engine and hps_cli know nothing of MPI.
add_library(hps_mpi STATIC mpi_exchange.cpp mpi_session.cpp mpi_batch_spread.cpp)
target_include_directories(hps_mpi PRIVATE ${PROJECT_SOURCE_DIR})
# The C API only (the C++ bindings were removed from MPI 3).
target_compile_definitions(hps_mpi PUBLIC OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
target_link_libraries(hps_mpi PUBLIC hps_cli MPI::MPI_CXX PRIVATE hps_warnings)
