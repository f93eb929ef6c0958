# hps's own SQP: the exact-Hessian backend and its parts (KKT residuals,
# convexification of the Hessian, the QP polish); the QP itself is engine/qp.
target_sources(hps_engine PRIVATE
    sqp_kkt.cpp sqp_convexification.cpp sqp_qp_polish.cpp sqp_backend.cpp
    # The backend is internal (MpcController builds it by make_sqp_backend).
    sqp_backend.hpp
  PUBLIC FILE_SET HEADERS BASE_DIRS ${PROJECT_SOURCE_DIR}/engine FILES
    sqp_kkt.hpp sqp_convexification.hpp sqp_qp_polish.hpp)
