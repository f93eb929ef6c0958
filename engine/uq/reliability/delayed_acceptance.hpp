#pragma once

// Delayed acceptance (Christen & Fox 2005) for subset simulation's chains:
// a candidate is first screened on the surrogate, and only a candidate that
// passes costs a closed loop.
//
// On the level g > b, stage 1 uses the soft approximate target
// w(z) = Φ((ĝ(z) + μ − b)/s + k) — for k = 0 the probability that the true
// g is beyond b if g − ĝ were N(μ, s²); k > 0 softens it — and passes the candidate ẑ with probability
// min(1, w(ẑ)/w(z)); stage 2 runs its closed loop and accepts it iff
// g(ẑ) > b and with probability min(1, w(z)/w(ẑ)). The proposal leaves the
// standard normal invariant, so the chain keeps exactly the conditional
// distribution φ(z) I(g(z) > b)/P as its stationary one, however wrong the
// surrogate: w is positive everywhere, so it covers the true region, and a
// bad w only costs closed loops that are rejected at stage 2.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace hps::uq::reliability {

// log Φ(x), finite for every x: NaN or below −1e6 counts as −1e6, so that the
// screen's weight is positive wherever the surrogate has a value.
double log_normal_cdf(double x);

// The first stage's target on one level: log w(ĝ) = log Φ((ĝ + offset − b)/spread + margin).
struct SurrogateScreen {
  double threshold = 0.0;  // b
  double offset = 0.0;     // μ: the surrogate's mean error g − ĝ near b
  double spread = 1.0;     // s > 0: its standard deviation there; ∞ screens nothing out
  double margin = 0.0;     // k ≥ 0: w is Φ(k) at the surrogate's estimate of the threshold
  double log_weight(double surrogate_value) const;
};

// The screen of the level g > b from a level's points where both g and ĝ are
// known: μ and s are the mean and the standard deviation of g − ĝ over the
// `count` points whose ĝ lies nearest to b (points without finite values
// left out), s times `spread_scale` and at least 1e-9 (1 + |b|). With fewer
// than three such points, s = ∞.
SurrogateScreen fit_surrogate_screen(const Eigen::VectorXd& g, const Eigen::VectorXd& surrogate, double threshold,
                                     std::int64_t count, double spread_scale, double margin);

// Stage 1: whether the candidate goes on to its closed loop, for a uniform u.
bool passes_screen(double log_weight_candidate, double log_weight_current, double u);
// Stage 2: whether the candidate whose closed loop gave g_candidate becomes
// the chain's state, for another uniform u.
bool accepted_after_screen(double g_candidate, double threshold, double log_weight_candidate,
                           double log_weight_current, double u);

}  // namespace hps::uq::reliability
