target_sources(hps_engine PRIVATE
    model.cpp mpc_problem.cpp linear_control.cpp terminal.cpp lgl_transcription.cpp
    mpc_options.cpp mpc_summary.cpp plant.cpp plant_watching.cpp mpc_controller.cpp closed_loop.cpp model_registry.cpp
    setting_checks.cpp sqp_options.cpp
    steady_state.cpp equation_model.cpp
  PUBLIC FILE_SET HEADERS BASE_DIRS ${PROJECT_SOURCE_DIR}/engine FILES
    model.hpp autodiff_model.hpp mpc_problem.hpp linear_control.hpp terminal.hpp
    lgl_transcription.hpp mpc_options.hpp sqp_options.hpp slsqp_options.hpp mpc_summary.hpp nlp_backend.hpp nlp_backends.hpp
    nlp_multipliers.hpp
    plant.hpp plant_watch.hpp
    mpc_controller.hpp closed_loop.hpp model_registry.hpp setting_checks.hpp steady_state.hpp
    equation_model.hpp)
add_subdirectory(sqp)
add_subdirectory(slsqp)
