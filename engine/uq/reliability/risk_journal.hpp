#pragma once

// The closed loops an estimate has run, batch after batch, so that an
// interrupted estimate resumes to the same bits. Every estimator draws its
// points from seeded streams and chooses what to evaluate next from the
// values it has seen, so giving back the recorded values at the recorded
// points brings it to where it stopped without running a loop; from there it
// goes on as an uninterrupted estimate would.

#include <cstdint>
#include <functional>
#include <vector>

#include <Eigen/Core>

#include "hps/uq/reliability/limit_state.hpp"

namespace hps::uq::reliability {

// One evaluate() call: its points and what the limit state gave there.
struct JournalBatch {
  Eigen::MatrixXd z;  // dimension × n
  LimitStateValues values;
};

struct RiskJournal {
  std::vector<JournalBatch> batches;
  std::int64_t runs() const;
};

// The inner limit state behind a journal: evaluate() first gives back the
// journal's batches in order — each must be at bit for bit the recorded
// points, else std::runtime_error (the journal is of another estimate) —
// and then evaluates the inner one, appends the batch and calls `on_batch`
// (which may write a checkpoint; may be empty).
class JournaledLimitState final : public LimitState {
 public:
  JournaledLimitState(LimitState& inner, RiskJournal& journal, std::function<void(const RiskJournal&)> on_batch);

  int dimension() const override { return inner_.dimension(); }
  LimitStateValues evaluate(const Eigen::MatrixXd& z) override;
  Eigen::VectorXd parameters(const Eigen::Ref<const Eigen::VectorXd>& z) const override { return inner_.parameters(z); }

  // Batches given back from the journal so far.
  std::size_t replayed() const { return replayed_; }

 private:
  LimitState& inner_;
  RiskJournal& journal_;
  std::function<void(const RiskJournal&)> on_batch_;
  std::size_t replayed_ = 0;
};

}  // namespace hps::uq::reliability
