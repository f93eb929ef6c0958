#include "hps/uq/reliability/shared_batch.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>

namespace hps::uq::reliability {

class SharedBatch::View final : public LimitState {
 public:
  View(SharedBatch& batch, int event) : batch_(batch), event_(event) {}
  int dimension() const override { return batch_.loops_.dimension(); }
  LimitStateValues evaluate(const Eigen::MatrixXd& z) override { return batch_.values(event_, z); }
  Eigen::VectorXd parameters(const Eigen::Ref<const Eigen::VectorXd>& z) const override {
    return batch_.loops_.parameters(z);
  }

 private:
  SharedBatch& batch_;
  int event_;
};

SharedBatch::SharedBatch(EventLimitStates& loops, RunObserver* observer, std::int64_t expected, bool may_stop)
    : loops_(loops), observer_(observer), may_stop_(may_stop), start_(std::chrono::steady_clock::now()) {
  progress_.total = std::max<std::int64_t>(0, expected);
  for (int i = 0; i < loops.events(); ++i) views_.push_back(std::make_unique<View>(*this, i));
}

SharedBatch::~SharedBatch() = default;

LimitState& SharedBatch::event(int i) {
  if (i < 0 || i >= static_cast<int>(views_.size())) throw std::out_of_range("SharedBatch::event: no such event");
  return *views_[static_cast<std::size_t>(i)];
}

LimitStateValues SharedBatch::values(int event, const Eigen::MatrixXd& z) {
  // The same batch is the same points bit for bit (every estimator draws
  // them from seeded streams), not merely equal values.
  const bool held = holds_batch_ && z_.rows() == z.rows() && z_.cols() == z.cols() &&
                    (z.size() == 0 || std::memcmp(z_.data(), z.data(), sizeof(double) * static_cast<std::size_t>(z.size())) == 0);
  if (!held) {
    if (may_stop_ && observer_ && observer_->stop_requested()) {
      throw StudyStopped("risk estimate stopped by its observer after " + std::to_string(progress_.done) +
                         " closed loops");
    }
    values_ = loops_.evaluate(z);
    z_ = z;
    holds_batch_ = true;
    progress_.done += z.cols();
    progress_.failed += values_.front().failed_runs;
    progress_.total = std::max(progress_.total, progress_.done);
    progress_.elapsed_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    if (observer_) observer_->on_sample(progress_);
  }
  return values_[static_cast<std::size_t>(event)];
}

void SharedBatch::finish() {
  progress_.elapsed_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (observer_) observer_->on_finish(progress_);
}

}  // namespace hps::uq::reliability
