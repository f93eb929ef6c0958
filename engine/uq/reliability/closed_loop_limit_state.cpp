#include "hps/uq/reliability/closed_loop_limit_state.hpp"

#include <algorithm>
#include <atomic>
#include <mutex>
#include <stdexcept>
#include <string>
#include <tuple>

#include <oneapi/tbb/enumerable_thread_specific.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>

#include "hps/mpc/closed_loop.hpp"
#include "hps/uq/reliability/standard_normal_space.hpp"
#include "hps/uq/study/run_observer.hpp"
#include "hps/uq/study/run_sample.hpp"

namespace hps::uq::reliability {
namespace {

// What a loop watches for the event (an inactive watch when nothing).
mpc::PlantWatch watch_of(const Scenario& scenario, const Event& event) {
  return scenario_for_event(scenario, event).mpc.plant_watch;
}

bool same_watch(const mpc::PlantWatch& a, const mpc::PlantWatch& b) {
  return std::tie(a.state, a.maximum, a.from, a.to, a.interpolate) ==
         std::tie(b.state, b.maximum, b.from, b.to, b.interpolate);
}

}  // namespace

struct ClosedLoopEvents::Workers {
  explicit Workers(int threads) : arena(threads) {}
  tbb::task_arena arena;
  tbb::enumerable_thread_specific<std::unique_ptr<mpc::ClosedLoop>> loops;
  std::mutex asking;  // the stop request is asked one call at a time
};

ClosedLoopEvents::ClosedLoopEvents(const Scenario& scenario, std::vector<Event> events, int threads)
    : scenario_(scenario), events_(std::move(events)), workers_(std::make_unique<Workers>(threads)) {
  if (events_.empty()) throw std::invalid_argument("ClosedLoopEvents: no event");
  const Event* watching = nullptr;
  for (const Event& e : events_) {
    const bool watched = checks_between_instants(e, scenario);
    watched_.push_back(watched);
    if (!watched) continue;
    if (!watching) {
      watching = &e;
    } else if (!same_watch(watch_of(scenario, e), watch_of(scenario, *watching))) {
      throw std::invalid_argument("ClosedLoopEvents: the events \"" + watching->name + "\" and \"" + e.name +
                                  "\" watch the plant differently between instants (one watch per closed loop)");
    }
  }
  if (watching) scenario_ = scenario_for_event(scenario, *watching);
  quantities_ = static_cast<int>(scenario_.quantity_names().size());
  for (const UncertainParameter& p : scenario_.uncertain) germs_.push_back(p.distribution.germ());
  const int instants = scenario_.problem.steps() + 1;
  times_.resize(instants);
  for (int k = 0; k < instants; ++k) times_(k) = scenario_.problem.time_of_step(k);
}

ClosedLoopEvents::~ClosedLoopEvents() = default;

Eigen::VectorXd ClosedLoopEvents::parameters(const Eigen::Ref<const Eigen::VectorXd>& z) const {
  return scenario_.theta_from_germ(germs_from_standard_normal(germs_, z));
}

std::vector<LimitStateValues> ClosedLoopEvents::evaluate(const Eigen::MatrixXd& z) {
  std::vector<LimitStateValues> v(events_.size());
  for (LimitStateValues& e : v) {
    e.g.resize(z.cols());
    e.time.resize(z.cols());
  }
  std::vector<char> failed(static_cast<std::size_t>(z.cols()), 0);
  const int instants = static_cast<int>(times_.size());
  std::atomic<bool> stopped{false};
  const auto stop_now = [&] {
    if (stopped.load(std::memory_order_relaxed)) return true;
    if (!stop_requested_) return false;
    std::lock_guard lock(workers_->asking);
    if (stop_requested_()) stopped.store(true, std::memory_order_relaxed);
    return stopped.load(std::memory_order_relaxed);
  };
  workers_->arena.execute([&] {
    tbb::parallel_for(Eigen::Index{0}, z.cols(), [&](Eigen::Index i) {
      if (stop_now()) return;
      std::unique_ptr<mpc::ClosedLoop>& loop = workers_->loops.local();
      if (!loop) loop = std::make_unique<mpc::ClosedLoop>(scenario_.model, scenario_.problem, scenario_.mpc);
      Sample sample;
      sample.index = runs_ + i;
      sample.xi = germs_from_standard_normal(germs_, z.col(i));
      sample.theta = scenario_.theta_from_germ(sample.xi);
      const SampleResult r = run_sample_safely(*loop, sample, quantities_, instants);
      for (std::size_t e = 0; e < events_.size(); ++e) {
        const EventMargin m = loop_margin(events_[e], watched_[e] != 0, r.values, times_, r.watched_times);
        v[e].g(i) = m.margin;
        v[e].time(i) = m.time;
      }
      failed[static_cast<std::size_t>(i)] = r.failed;
    });
  });
  if (stopped.load()) {
    throw StudyStopped("risk estimate stopped by its observer inside a batch of " + std::to_string(z.cols()) +
                       " closed loops (the batch is dropped)");
  }
  std::int64_t failed_runs = 0;
  for (char f : failed) failed_runs += f;
  for (LimitStateValues& e : v) e.failed_runs = failed_runs;
  runs_ += z.cols();
  return v;
}

std::vector<std::vector<std::size_t>> closed_loop_groups(const Scenario& scenario,
                                                         const std::vector<const Event*>& events) {
  std::vector<std::vector<std::size_t>> groups;
  std::vector<mpc::PlantWatch> watches;  // groups[g]'s
  std::vector<std::size_t> unwatched;
  for (std::size_t i = 0; i < events.size(); ++i) {
    if (!checks_between_instants(*events[i], scenario)) {
      unwatched.push_back(i);
      continue;
    }
    const mpc::PlantWatch w = watch_of(scenario, *events[i]);
    std::size_t g = 0;
    while (g < watches.size() && !same_watch(watches[g], w)) ++g;
    if (g == watches.size()) {
      watches.push_back(w);
      groups.emplace_back();
    }
    groups[g].push_back(i);
  }
  if (unwatched.empty()) return groups;
  if (groups.empty()) return {unwatched};
  std::vector<std::size_t>& first = groups.front();
  first.insert(first.end(), unwatched.begin(), unwatched.end());
  std::sort(first.begin(), first.end());
  return groups;
}

}  // namespace hps::uq::reliability
