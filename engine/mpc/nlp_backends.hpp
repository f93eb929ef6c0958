#pragma once

#include <memory>

#include "hps/mpc/lgl_transcription.hpp"
#include "hps/mpc/nlp_backend.hpp"
#include "hps/mpc/slsqp_options.hpp"
#include "hps/mpc/sqp_options.hpp"

namespace hps::mpc {

// The backends a SolverPlan composes, each built from its own settings only.
// Declared here and defined in their rooms (engine/mpc/sqp, engine/mpc/slsqp),
// so that the controller builds them without including them: the backends
// include engine/mpc's interfaces, never the other way round.
std::unique_ptr<NlpBackend> make_sqp_backend(const LglTranscription& nlp, const SqpOptions& options);
std::unique_ptr<NlpBackend> make_slsqp_backend(const LglTranscription& nlp, const SlsqpOptions& options);

}  // namespace hps::mpc
