#pragma once

// The scalar limit state the estimators work on: g(z) on the standard-normal
// space of the germs (one coordinate per uncertain parameter), with the
// event ⇔ g(z) > 0. For a closed loop, g is the event's worst margin over its
// window (closed_loop_limit_state.hpp); tests use analytic functions.

#include <cstdint>
#include <functional>
#include <limits>
#include <vector>

#include <Eigen/Core>

namespace hps::uq::reliability {

// A batch of limit-state values, one per column of the points.
struct LimitStateValues {
  Eigen::VectorXd g;     // the margins (−∞ for a loop with no finite value in the window)
  Eigen::VectorXd time;  // the instant of each margin (NaN where none)
  std::int64_t failed_runs = 0;  // closed loops that failed (counted by the instants they reached)
};

class LimitState {
 public:
  virtual ~LimitState() = default;
  virtual int dimension() const = 0;
  // g at the columns of z (dimension × n); must not depend on how the batch
  // is spread over threads, nor on the batch's other columns.
  virtual LimitStateValues evaluate(const Eigen::MatrixXd& z) = 0;
  // The model's parameters at a point (for the record of hits); z itself for
  // an analytic limit state.
  virtual Eigen::VectorXd parameters(const Eigen::Ref<const Eigen::VectorXd>& z) const { return z; }
};

// Several events' limit states on one evaluation of each point: the closed
// loop at a point answers every event on its trajectory, so the events'
// values come from one run of the batch (closed_loop_limit_state.hpp).
class EventLimitStates {
 public:
  virtual ~EventLimitStates() = default;
  virtual int dimension() const = 0;
  virtual int events() const = 0;
  // Every event's values at the columns of z, in event order; each as
  // LimitState::evaluate would give it (failed_runs counts the batch's
  // failed closed loops, the same for every event).
  virtual std::vector<LimitStateValues> evaluate(const Eigen::MatrixXd& z) = 0;
  virtual Eigen::VectorXd parameters(const Eigen::Ref<const Eigen::VectorXd>& z) const = 0;
};

// g given as a function of one point; evaluated serially (tests, surrogates).
class FunctionLimitState final : public LimitState {
 public:
  FunctionLimitState(int dimension, std::function<double(const Eigen::Ref<const Eigen::VectorXd>&)> g)
      : dimension_(dimension), g_(std::move(g)) {}
  int dimension() const override { return dimension_; }
  LimitStateValues evaluate(const Eigen::MatrixXd& z) override {
    LimitStateValues v;
    v.g.resize(z.cols());
    v.time = Eigen::VectorXd::Constant(z.cols(), std::numeric_limits<double>::quiet_NaN());
    for (Eigen::Index i = 0; i < z.cols(); ++i) v.g(i) = g_(z.col(i));
    return v;
  }

 private:
  int dimension_;
  std::function<double(const Eigen::Ref<const Eigen::VectorXd>&)> g_;
};

}  // namespace hps::uq::reliability
