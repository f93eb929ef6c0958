#pragma once

// One share of a Monte Carlo or importance-sampling estimate, for a batch
// scheduler (`hps risk --shard i/K`, then `hps merge`). Both estimators draw
// every batch's points from seeded streams before they see a value, so
// shard i runs batch b of the estimate exactly when b mod K = i and records
// those batches in a journal (risk_journal.hpp); the other batches get no
// closed loop. Interleaving the K journals gives the journal of the whole
// estimate, which an estimate given it replays without running a loop: the
// bits of one process. Subset simulation and auto cannot be cut so: each
// level's points (auto's method) follow from the closed loops before them.

#include <vector>

#include "hps/uq/reliability/limit_state.hpp"
#include "hps/uq/reliability/risk_journal.hpp"

namespace hps::uq::reliability {

struct RiskShard {
  int index = 0;  // 0 ≤ index < count
  int count = 1;
};

// The inner limit state on the shard's own batches, each appended to `own`;
// every other batch is given back as g = −∞ (no event) without running.
class ShardLimitState final : public LimitState {
 public:
  ShardLimitState(LimitState& inner, RiskShard shard, RiskJournal& own) : inner_(inner), shard_(shard), own_(own) {}
  int dimension() const override { return inner_.dimension(); }
  LimitStateValues evaluate(const Eigen::MatrixXd& z) override;
  Eigen::VectorXd parameters(const Eigen::Ref<const Eigen::VectorXd>& z) const override { return inner_.parameters(z); }

 private:
  LimitState& inner_;
  RiskShard shard_;
  RiskJournal& own_;
  long long batches_ = 0;
};

// The journal of the whole estimate from its shards' journals, shard i's at
// position i: batch b is shard (b mod K)'s next. Throws std::invalid_argument
// when the shards' batch counts are not those of one estimate cut K ways.
RiskJournal interleave_shard_journals(const std::vector<const RiskJournal*>& shards);

}  // namespace hps::uq::reliability
