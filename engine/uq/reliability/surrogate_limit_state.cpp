#include "hps/uq/reliability/surrogate_limit_state.hpp"

#include <algorithm>

#include "hps/uq/reliability/standard_normal_space.hpp"

namespace hps::uq::reliability {

SurrogateLimitState::SurrogateLimitState(chaos::Expansion expansion, std::vector<chaos::Germ> germs,
                                         const Event& event, int quantities, Eigen::VectorXd times, bool watched)
    : expansion_(std::move(expansion)),
      germs_(std::move(germs)),
      event_(event),
      quantities_(quantities),
      times_(std::move(times)),
      watched_(watched) {}

LimitStateValues SurrogateLimitState::evaluate(const Eigen::MatrixXd& z) {
  LimitStateValues v;
  v.g.resize(z.cols());
  v.time.resize(z.cols());
  // Chunks bound the memory of the trajectories (outputs × chunk).
  constexpr Eigen::Index chunk = 2048;
  for (Eigen::Index first = 0; first < z.cols(); first += chunk) {
    const Eigen::Index n = std::min(chunk, z.cols() - first);
    Eigen::MatrixXd xi(z.rows(), n);
    for (Eigen::Index i = 0; i < n; ++i) xi.col(i) = germs_from_standard_normal(germs_, z.col(first + i));
    const Eigen::MatrixXd y = expansion_.evaluate_batch(xi);
    for (Eigen::Index i = 0; i < n; ++i) {
      const EventMargin m = loop_margin_flat(event_, watched_, y.col(i), quantities_, times_);
      v.g(first + i) = m.margin;
      v.time(first + i) = m.time;
    }
  }
  return v;
}

}  // namespace hps::uq::reliability
