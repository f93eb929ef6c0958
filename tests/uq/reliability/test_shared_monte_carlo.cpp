#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "hps/uq/reliability/event_loops.hpp"
#include "hps/uq/reliability/monte_carlo_risk.hpp"
#include "hps/uq/reliability/risk_study.hpp"
#include "hps/uq/reliability/shared_batch.hpp"
#include "tests/support/analytic_limit_states.hpp"
#include "tests/support/same_estimate.hpp"
#include "tests/support/shipped_scenarios.hpp"

// Monte Carlo of several events on one set of closed loops: each event's
// estimate has the bits of its estimate alone, every batch is run once for
// all events (also when resumed from journals that hold different batches),
// and the observer counts the closed loops that ran.

namespace {

namespace rel = hps::uq::reliability;
using hps::testing::TwoPlanes;

struct Recorder final : hps::uq::RunObserver {
  std::vector<hps::uq::RunProgress> samples, finishes;
  void on_sample(const hps::uq::RunProgress& p) override { samples.push_back(p); }
  void on_finish(const hps::uq::RunProgress& p) override { finishes.push_back(p); }
};

rel::MonteCarloRiskOptions plane_options() {
  rel::MonteCarloRiskOptions o;
  o.runs = 5000;
  o.batch = 1024;
  o.seed = 11;
  return o;
}

rel::RiskEstimate alone(int k) {
  rel::FunctionLimitState g(2, [k](const Eigen::Ref<const Eigen::VectorXd>& z) { return TwoPlanes::plane(k, z); });
  return rel::estimate_monte_carlo(g, plane_options());
}

TEST(SharedMonteCarlo, EachEventHasTheBitsOfItsEstimateAloneFromOneRunPerPoint) {
  TwoPlanes planes;
  Recorder recorder;
  rel::SharedBatch batch(planes, &recorder, 5000);
  const std::vector<rel::RiskEstimate> both =
      rel::estimate_monte_carlo(std::vector<rel::LimitState*>{&batch.event(0), &batch.event(1)}, plane_options());
  batch.finish();
  EXPECT_EQ(planes.evaluated, 5000);  // not 10,000
  for (int k = 0; k < 2; ++k) hps::testing::expect_same_estimate(both[k], alone(k));
  // The binomial check: 5,000 points at P = 0.01 and 0.05 hit within 4 sd.
  EXPECT_NEAR(both[0].probability, 0.01, 4 * std::sqrt(0.01 * 0.99 / 5000));
  EXPECT_NEAR(both[1].probability, 0.05, 4 * std::sqrt(0.05 * 0.95 / 5000));
  EXPECT_GT(both[1].hits, both[0].hits);
  ASSERT_EQ(recorder.samples.size(), 5u);  // batches of 1,024: 4 whole, then 904
  EXPECT_EQ(recorder.samples[0].done, 1024);
  EXPECT_EQ(recorder.samples.back().done, 5000);
  EXPECT_EQ(recorder.samples.back().total, 5000);
  ASSERT_EQ(recorder.finishes.size(), 1u);
  EXPECT_EQ(recorder.finishes[0].done, 5000);
}

// A checkpoint may hold more batches of one event than of another (one
// written by estimates run event after event): a batch is run again only
// for the events whose journal lacks it, and the estimates are the bits of
// an uninterrupted run; the last event's journal completes each new batch
// (on_batch once per batch).
TEST(SharedMonteCarlo, ResumesFromJournalsOfUnequalLengthToTheSameBits) {
  rel::RiskJournal first, second;
  {
    TwoPlanes planes;
    rel::SharedBatch batch(planes, nullptr, 5000);
    rel::JournaledLimitState a(batch.event(0), first, nullptr), b(batch.event(1), second, nullptr);
    rel::estimate_monte_carlo(std::vector<rel::LimitState*>{&a, &b}, plane_options());
  }
  ASSERT_EQ(first.batches.size(), 5u);
  first.batches.resize(3);
  second.batches.resize(1);
  TwoPlanes planes;
  Recorder recorder;
  // The first event's journal says what is left, as estimate_monte_carlo_risks reads it.
  const std::int64_t expected = rel::expected_runs(5000, 1024, std::nullopt, &first);
  EXPECT_EQ(expected, 5000 - 3 * 1024);
  rel::SharedBatch batch(planes, &recorder, expected);
  int batches_written = 0;
  rel::JournaledLimitState a(batch.event(0), first, nullptr),
      b(batch.event(1), second, [&](const rel::RiskJournal&) { ++batches_written; });
  const std::vector<rel::RiskEstimate> resumed =
      rel::estimate_monte_carlo(std::vector<rel::LimitState*>{&a, &b}, plane_options());
  for (int k = 0; k < 2; ++k) hps::testing::expect_same_estimate(resumed[k], alone(k));
  EXPECT_EQ(planes.evaluated, 5000 - 1024);  // batches 2-5 (the second event lacked 2 and 3)
  EXPECT_EQ(batches_written, 4);
  EXPECT_EQ(recorder.samples.back().done, 5000 - 1024);
  EXPECT_EQ(first.batches.size(), 5u);
  EXPECT_EQ(second.batches.size(), 5u);
}

TEST(SharedMonteCarlo, ShardsExpectTheirOwnBatches) {
  EXPECT_EQ(rel::expected_runs(2100, 1024, rel::RiskShard{0, 2}, nullptr), 1024 + 52);
  EXPECT_EQ(rel::expected_runs(2100, 1024, rel::RiskShard{1, 2}, nullptr), 1024);
  EXPECT_EQ(rel::expected_runs(2100, 1024, rel::RiskShard{2, 3}, nullptr), 52);
  EXPECT_EQ(rel::expected_runs(2100, 1024, std::nullopt, nullptr), 2100);
}

// An event after the initial instant.
hps::uq::Event event(const hps::uq::Scenario& s, const char* name, const char* quantity,
                     hps::uq::EventDirection direction, double level, hps::uq::EventCheck check) {
  hps::uq::Event e;
  e.name = name;
  e.quantity = quantity;
  const std::vector<std::string> names = s.quantity_names();
  e.quantity_index = static_cast<int>(std::find(names.begin(), names.end(), quantity) - names.begin());
  e.direction = direction;
  e.level = level;
  e.window_start = s.problem.sample_time;
  e.window_end = s.problem.final_time;
  e.check = check;
  return e;
}

// The closed loops: at the instants and on the integration grid, a state and
// an input, two watches (two sets of loops); each estimate the bits of its
// estimate alone, on one thread and on two, each event hit. The loops'
// first minute (41 solves instead of 121) holds every hit: T's deviation
// stays in [-0.05, 3.9] after the first solve, u2 above -50.
TEST(SharedMonteCarlo, ClosedLoopEventsHaveTheBitsOfTheirEstimatesAlone) {
  using hps::uq::EventCheck;
  using hps::uq::EventDirection;
  hps::uq::Scenario s = hps::testing::shipped_scenario("cstr_paper.toml");
  s.problem.final_time = 1.0;
  const std::vector<hps::uq::Event> events = {
      event(s, "warm", "T", EventDirection::Above, 3.7, EventCheck::Instants),
      event(s, "warm_between", "T", EventDirection::Above, 3.7, EventCheck::Integration),
      event(s, "strong_cooling", "u2", EventDirection::Below, -40.0, EventCheck::Instants),
      event(s, "cold_between", "T", EventDirection::Below, -0.02, EventCheck::Integration),
      event(s, "hot_between", "T", EventDirection::Above, 3.5, EventCheck::Integration),
  };
  std::vector<const hps::uq::Event*> chosen;
  for (const hps::uq::Event& e : events) chosen.push_back(&e);
  const std::vector<std::vector<std::size_t>> groups = rel::closed_loop_groups(s, chosen);
  ASSERT_EQ(groups.size(), 2u);  // T's maximum, T's minimum
  EXPECT_EQ(groups[0], (std::vector<std::size_t>{0, 1, 2, 4}));
  EXPECT_EQ(groups[1], (std::vector<std::size_t>{3}));

  rel::RiskOptions o;
  o.method = rel::RiskMethod::MonteCarlo;
  o.max_runs = 1100;
  o.seed = 3;
  Recorder recorder;
  o.observer = &recorder;
  o.threads = 2;
  const std::vector<rel::RiskEstimate> two = rel::estimate_monte_carlo_risks(s, chosen, o);
  EXPECT_EQ(recorder.finishes.size(), 2u);
  std::int64_t ran = 0;
  for (const hps::uq::RunProgress& p : recorder.finishes) ran += p.done;
  EXPECT_EQ(ran, 2 * 1100);  // not 5 × 1,100
  o.observer = nullptr;
  o.threads = 1;
  const std::vector<rel::RiskEstimate> one = rel::estimate_monte_carlo_risks(s, chosen, o);
  ASSERT_EQ(two.size(), events.size());
  for (std::size_t i = 0; i < events.size(); ++i) {
    SCOPED_TRACE(events[i].name);
    const rel::RiskEstimate single = rel::estimate_risk(s, events[i], o);
    hps::testing::expect_same_estimate(two[i], single);
    hps::testing::expect_same_estimate(one[i], single);
  }
  for (const auto& e : two) EXPECT_GT(e.hits, 0);
  EXPECT_GE(two[1].hits, two[0].hits);  // between instants too
}

}  // namespace
