#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "hps/uq/reliability/monte_carlo_risk.hpp"
#include "hps/uq/reliability/risk_journal.hpp"
#include "hps/uq/reliability/risk_study.hpp"
#include "hps/uq/reliability/shared_batch.hpp"
#include "tests/support/analytic_limit_states.hpp"
#include "tests/support/cstr_events.hpp"
#include "tests/support/same_estimate.hpp"
#include "tests/support/shipped_scenarios.hpp"

// RunObserver::stop_requested in the risk estimates: asked before each batch
// of closed loops and before each loop of a batch, a request ends every
// estimator with StudyStopped, its journal holding exactly the batches that
// ran whole (none of the batch it cut), and a resume from that journal has
// the bits of an estimate never stopped.

namespace {

namespace rel = hps::uq::reliability;
using hps::testing::warm_after_start;
using hps::uq::RunProgress;
using hps::uq::StudyStopped;
using hps::testing::TwoPlanes;

// Asks to stop once `batches` batches of the estimate's closed loops have
// been reported (the reports of `phase` earlier studies before it skipped:
// a surrogate's gPC study ends with on_finish), at the `then_asks`-th
// question after that: 0 stops before the next batch, 1 + k lets the next
// batch start k loops first. Records every report of the estimate.
class StopAfter final : public hps::uq::RunObserver {
 public:
  StopAfter(int phase, std::int64_t batches, std::int64_t then_asks)
      : phase_(phase), batches_(batches), then_asks_(then_asks) {}
  void on_sample(const RunProgress& p) override {
    if (finishes_.load() != phase_) return;
    reports.push_back(p);
    reported_.store(static_cast<std::int64_t>(reports.size()));
  }
  void on_finish(const RunProgress&) override { ++finishes_; }
  bool stop_requested() override {
    if (finishes_.load() != phase_ || reported_.load() < batches_) return false;
    return asked_++ >= then_asks_;
  }
  std::vector<RunProgress> reports;

 private:
  int phase_;
  std::int64_t batches_, then_asks_;
  std::atomic<int> finishes_{0};
  std::atomic<std::int64_t> reported_{0}, asked_{0};
};

rel::MonteCarloRiskOptions plane_options() {
  rel::MonteCarloRiskOptions o;
  o.runs = 5000;
  o.batch = 1024;
  o.seed = 11;
  return o;
}

// Between batches: the request after the second batch runs no third, both
// events' journals hold the two, and the resume runs only the other three.
TEST(RiskStop, MonteCarloOfSeveralEventsStopsBetweenBatchesAndResumesToTheSameBits) {
  std::vector<rel::RiskEstimate> whole;
  {
    TwoPlanes planes;
    rel::SharedBatch batch(planes, nullptr, 5000);
    whole = rel::estimate_monte_carlo(std::vector<rel::LimitState*>{&batch.event(0), &batch.event(1)}, plane_options());
  }
  rel::RiskJournal first, second;
  {
    TwoPlanes planes;
    StopAfter stop(0, 2, 0);
    rel::SharedBatch batch(planes, &stop, 5000);
    rel::JournaledLimitState a(batch.event(0), first, nullptr), b(batch.event(1), second, nullptr);
    EXPECT_THROW(rel::estimate_monte_carlo(std::vector<rel::LimitState*>{&a, &b}, plane_options()), StudyStopped);
    EXPECT_EQ(planes.evaluated, 2 * 1024);
    ASSERT_EQ(stop.reports.size(), 2u);
    EXPECT_EQ(stop.reports.back().done, 2 * 1024);
  }
  EXPECT_EQ(first.batches.size(), 2u);
  EXPECT_EQ(second.batches.size(), 2u);
  TwoPlanes planes;
  rel::SharedBatch batch(planes, nullptr, 5000);
  rel::JournaledLimitState a(batch.event(0), first, nullptr), b(batch.event(1), second, nullptr);
  const std::vector<rel::RiskEstimate> resumed =
      rel::estimate_monte_carlo(std::vector<rel::LimitState*>{&a, &b}, plane_options());
  EXPECT_EQ(planes.evaluated, 5000 - 2 * 1024);
  for (int k = 0; k < 2; ++k) hps::testing::expect_same_estimate(resumed[k], whole[k]);
}

// A SharedBatch that may not stop (processes sharing the batch) does not ask.
TEST(RiskStop, ABatchThatMayNotStopDoesNotAsk) {
  TwoPlanes planes;
  StopAfter stop(0, 0, 0);  // would stop at once
  rel::SharedBatch batch(planes, &stop, 5000, false);
  EXPECT_NO_THROW(rel::estimate_monte_carlo(std::vector<rel::LimitState*>{&batch.event(0)}, plane_options()));
  EXPECT_EQ(planes.evaluated, 5000);
}

// `o` stopped inside the batch after `batches` whole ones (of the estimate's
// own loops, the surrogate's gPC study before it when `phase` is 1), then
// resumed from its journal: StudyStopped, the journal exactly the whole
// batches, and the resumed estimate the bits of the uninterrupted one. The
// loops' first minute (41 solves instead of 121) holds the event's hits.
void expect_stops_inside_a_batch_and_resumes(rel::RiskOptions o, int phase, std::int64_t batches) {
  hps::uq::Scenario s = hps::testing::shipped_scenario("cstr_paper.toml");
  s.problem.final_time = 1.0;
  const hps::uq::Event event = warm_after_start(s);
  o.threads = 2;
  const rel::RiskEstimate whole = rel::estimate_risk(s, event, o);

  rel::RiskJournal journal;
  rel::RiskOptions stopped = o;
  stopped.journal = &journal;
  std::int64_t written = 0;
  stopped.on_batch = [&](const rel::RiskJournal&) { ++written; };
  StopAfter stop(phase, batches, 1 + 3);  // the next batch starts 3 loops, then stops
  stopped.observer = &stop;
  EXPECT_THROW(rel::estimate_risk(s, event, stopped), StudyStopped);
  ASSERT_EQ(static_cast<std::int64_t>(stop.reports.size()), batches);
  EXPECT_EQ(static_cast<std::int64_t>(journal.batches.size()), batches);  // the cut batch is not in it
  EXPECT_EQ(written, batches);
  EXPECT_EQ(journal.runs(), stop.reports.back().done);
  EXPECT_LT(journal.runs() + whole.surrogate_runs, whole.runs);  // it stopped early

  rel::RiskOptions resumed = o;
  resumed.journal = &journal;
  const rel::RiskEstimate again = rel::estimate_risk(s, event, resumed);
  hps::testing::expect_same_estimate(again, whole);
  EXPECT_EQ(again.levels.size(), whole.levels.size());
}

TEST(RiskStop, MonteCarloStopsInsideABatchAndResumesToTheSameBits) {
  rel::RiskOptions o;
  o.method = rel::RiskMethod::MonteCarlo;
  o.max_runs = 1100;  // batches of 1,024 and 76
  o.seed = 5;
  expect_stops_inside_a_batch_and_resumes(o, 0, 1);
}

TEST(RiskStop, SubsetSimulationStopsInsideABatchAndResumesToTheSameBits) {
  rel::RiskOptions o;
  o.method = rel::RiskMethod::Subset;
  o.subset_chains = rel::SubsetChains::Plain;
  o.samples_per_level = 100;  // level 0, then steps of 10 chains
  o.max_runs = 300;
  o.seed = 4;
  expect_stops_inside_a_batch_and_resumes(o, 0, 3);
}

TEST(RiskStop, ImportanceSamplingStopsInsideABatchAndResumesToTheSameBits) {
  rel::RiskOptions o;
  o.method = rel::RiskMethod::Importance;
  o.max_runs = 36 + 1100;  // the 6 x 6 surrogate, then batches of 1,024 and 76
  o.seed = 4;
  expect_stops_inside_a_batch_and_resumes(o, 1, 1);
}

// Asked during the surrogate's gPC study, the estimate stops there.
TEST(RiskStop, ARequestDuringTheSurrogatesStudyStopsTheEstimate) {
  const hps::uq::Scenario s = hps::testing::shipped_scenario("cstr_paper.toml");
  rel::RiskOptions o;
  o.method = rel::RiskMethod::Importance;
  o.max_runs = 36 + 1100;
  o.threads = 2;
  StopAfter stop(0, 4, 0);  // after the gPC study's fourth sample
  o.observer = &stop;
  EXPECT_THROW(rel::estimate_risk(s, warm_after_start(s), o), StudyStopped);
  ASSERT_FALSE(stop.reports.empty());
  EXPECT_LT(stop.reports.back().done, 36);
}

}  // namespace
