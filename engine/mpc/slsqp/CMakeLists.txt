# NLopt's SLSQP as an NLP backend. Internal: its header includes NLopt's,
# which an installed program must not need.
target_sources(hps_engine PRIVATE slsqp_backend.cpp slsqp_backend.hpp)
