#pragma once

// The hps command-line program as a library entry point: a program of your
// own can register its models beside (or instead of) the built-in ones and
// offer every hps command on them:
//
//   int main(int argc, char** argv) {
//     hps::mpc::ModelRegistry models = hps::models::builtin_models();
//     models.add("my_plant", [] { return hps::mpc::make_model(MyPlant{}); });
//     return hps::cli::main(argc, argv, models);
//   }

#include <memory>

#include "hps/mpc/model_registry.hpp"
#include "hps/uq/distribution/block_exchange.hpp"
#include "hps/uq/reliability/batch_spread.hpp"

namespace hps::cli {

// The program running as several processes (MPI ranks; the hps program's
// tools/hps_mpi/): `hps run` spreads its blocks over them through an
// exchange, `hps risk` its batches of closed loops through a batch spread,
// and only rank 0 writes files or prints the report. Other commands are
// refused with more than one rank.
class Distribution {
 public:
  virtual ~Distribution() = default;
  virtual int rank() const = 0;
  virtual int ranks() const = 0;
  // Collective (every rank calls it) over each rank's `ok`: whether all
  // ranks passed true, and whether rank 0 did.
  struct Agreement {
    bool all_ok = true, rank0_ok = true;
  };
  virtual Agreement agree(bool ok) = 0;
  // Collective: the exchange of one study's blocks.
  virtual std::unique_ptr<uq::BlockExchange> exchange() = 0;
  // Collective: the sharing of `hps risk`'s batches of closed loops; null
  // where the distribution offers none (then `hps risk` is refused).
  virtual std::unique_ptr<uq::reliability::BatchSpread> batch_spread() { return nullptr; }
  // After an error was reported: while a study is under way (other ranks
  // may wait for this one) ends every rank with `exit_code`; else returns.
  virtual void failed(int exit_code) = 0;
};

// Parses the command line, runs one command with the models of `registry`
// (scenario files name them; `hps models` lists them) and returns the exit
// code: 0 success, 1 failed samples or loop, 2 bad input, 3 internal error.
// Prints the command's report on stdout and errors on stderr.
int main(int argc, char** argv, const mpc::ModelRegistry& registry);
// The same as one of the processes of `distribution` (may be null: one).
int main(int argc, char** argv, const mpc::ModelRegistry& registry, Distribution* distribution);

}  // namespace hps::cli
