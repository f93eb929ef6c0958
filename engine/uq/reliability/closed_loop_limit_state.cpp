#include "hps/uq/reliability/closed_loop_limit_state.hpp"

#include <oneapi/tbb/enumerable_thread_specific.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>

#include "hps/mpc/closed_loop.hpp"
#include "hps/uq/reliability/standard_normal_space.hpp"
#include "hps/uq/study/run_sample.hpp"

namespace hps::uq::reliability {

struct ClosedLoopLimitState::Workers {
  explicit Workers(int threads) : arena(threads) {}
  tbb::task_arena arena;
  tbb::enumerable_thread_specific<std::unique_ptr<mpc::ClosedLoop>> loops;
};

ClosedLoopLimitState::ClosedLoopLimitState(const Scenario& scenario, const Event& event, int threads)
    : scenario_(scenario_for_event(scenario, event)),
      event_(event),
      watched_(checks_between_instants(event, scenario)),
      quantities_(static_cast<int>(scenario_.quantity_names().size())),
      workers_(std::make_unique<Workers>(threads)) {
  for (const UncertainParameter& p : scenario_.uncertain) germs_.push_back(p.distribution.germ());
  const int instants = scenario_.problem.steps() + 1;
  times_.resize(instants);
  for (int k = 0; k < instants; ++k) times_(k) = scenario_.problem.time_of_step(k);
}

ClosedLoopLimitState::~ClosedLoopLimitState() = default;

Eigen::VectorXd ClosedLoopLimitState::parameters(const Eigen::Ref<const Eigen::VectorXd>& z) const {
  return scenario_.theta_from_germ(germs_from_standard_normal(germs_, z));
}

LimitStateValues ClosedLoopLimitState::evaluate(const Eigen::MatrixXd& z) {
  LimitStateValues v;
  v.g.resize(z.cols());
  v.time.resize(z.cols());
  std::vector<char> failed(static_cast<std::size_t>(z.cols()), 0);
  const int instants = static_cast<int>(times_.size());
  workers_->arena.execute([&] {
    tbb::parallel_for(Eigen::Index{0}, z.cols(), [&](Eigen::Index i) {
      std::unique_ptr<mpc::ClosedLoop>& loop = workers_->loops.local();
      if (!loop) loop = std::make_unique<mpc::ClosedLoop>(scenario_.model, scenario_.problem, scenario_.mpc);
      Sample sample;
      sample.index = runs_ + i;
      sample.xi = germs_from_standard_normal(germs_, z.col(i));
      sample.theta = scenario_.theta_from_germ(sample.xi);
      const SampleResult r = run_sample_safely(*loop, sample, quantities_, instants);
      const EventMargin m = loop_margin(event_, watched_, r.values, times_, r.watched_times);
      v.g(i) = m.margin;
      v.time(i) = m.time;
      failed[static_cast<std::size_t>(i)] = r.failed;
    });
  });
  for (char f : failed) v.failed_runs += f;
  runs_ += z.cols();
  failed_ += v.failed_runs;
  return v;
}

}  // namespace hps::uq::reliability
