#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <stdexcept>

#include "hps/uq/distribution/binary_codec.hpp"
#include "hps/uq/reliability/monte_carlo_risk.hpp"
#include "hps/uq/reliability/risk_checkpoint.hpp"
#include "hps/uq/reliability/risk_journal.hpp"
#include "hps/uq/reliability/subset_simulation.hpp"
#include "tests/support/same_estimate.hpp"

// An estimate stopped after some batches and resumed from its journal has
// the bits of an uninterrupted one and runs only the loops it had not run;
// the checkpoint file keeps the journal bit for bit and refuses damage.

namespace {

namespace rel = hps::uq::reliability;

// A plane at P = 1e-3 whose evaluations are counted.
struct CountedPlane {
  std::int64_t evaluated = 0;
  rel::FunctionLimitState g{2, [this](const Eigen::Ref<const Eigen::VectorXd>& z) {
                              ++evaluated;
                              return z(0) + z(1) - 3.090232306167813 * std::sqrt(2.0);
                            }};
};

struct Stopped {};

// Runs `estimate` with a journal, stopping after `stop_after` new batches.
template <class Estimate>
rel::RiskJournal interrupted(Estimate estimate, std::size_t stop_after) {
  CountedPlane plane;
  rel::RiskJournal journal;
  rel::JournaledLimitState g(plane.g, journal, [&](const rel::RiskJournal& j) {
    if (j.batches.size() == stop_after) throw Stopped{};
  });
  EXPECT_THROW(estimate(g), Stopped);
  EXPECT_EQ(journal.batches.size(), stop_after);
  EXPECT_EQ(plane.evaluated, journal.runs());
  return journal;
}

template <class Estimate>
void expect_resumes_to_the_same_bits(Estimate estimate, std::size_t stop_after) {
  CountedPlane whole_plane;
  const rel::RiskEstimate whole = estimate(whole_plane.g);
  rel::RiskJournal journal = interrupted(estimate, stop_after);
  // Through the checkpoint file's encoding, as a resume reads it.
  rel::RiskCheckpoint saved;
  saved.events.emplace_back("plane", journal);
  const rel::RiskCheckpoint read = rel::decode_risk_checkpoint(rel::encode_risk_checkpoint(saved), "test");
  rel::RiskJournal resumed_journal = read.events.at(0).second;
  const std::int64_t already = resumed_journal.runs();
  CountedPlane plane;
  rel::JournaledLimitState g(plane.g, resumed_journal, nullptr);
  const rel::RiskEstimate resumed = estimate(g);
  hps::testing::expect_same_estimate(resumed, whole);
  EXPECT_EQ(g.replayed(), resumed_journal.batches.size());
  EXPECT_EQ(plane.evaluated, whole_plane.evaluated - already);  // none run twice
  EXPECT_GT(plane.evaluated, 0);
}

TEST(RiskJournal, SubsetSimulationResumesToTheSameBits) {
  const auto subset = [](rel::LimitState& g) {
    rel::SubsetOptions o;
    o.samples_per_level = 500;
    o.seed = 21;
    return rel::estimate_subset(g, o);
  };
  expect_resumes_to_the_same_bits(subset, 1);   // after level 0
  expect_resumes_to_the_same_bits(subset, 14);  // inside level 2
}

TEST(RiskJournal, MonteCarloResumesToTheSameBits) {
  const auto mc = [](rel::LimitState& g) {
    rel::MonteCarloRiskOptions o;
    o.runs = 5000;
    o.batch = 1000;
    o.seed = 4;
    return rel::estimate_monte_carlo(g, o);
  };
  expect_resumes_to_the_same_bits(mc, 2);
}

TEST(RiskJournal, AJournalOfAnotherEstimateIsRefused) {
  const auto subset = [](std::uint64_t seed) {
    return [seed](rel::LimitState& g) {
      rel::SubsetOptions o;
      o.samples_per_level = 500;
      o.seed = seed;
      return rel::estimate_subset(g, o);
    };
  };
  rel::RiskJournal journal = interrupted(subset(21), 3);
  CountedPlane plane;
  rel::JournaledLimitState g(plane.g, journal, nullptr);
  EXPECT_THROW(subset(22)(g), std::runtime_error);
  EXPECT_EQ(plane.evaluated, 0);
}

TEST(RiskCheckpoint, FileKeepsEveryBitAndRefusesDamage) {
  rel::RiskCheckpoint c;
  c.identity = {{"risk.seed", "3"}, {"scenario.mpc.horizon", "0.25"}};
  rel::RiskJournal j;
  rel::JournalBatch b;
  b.z = Eigen::MatrixXd::Random(2, 3);
  b.values.g = Eigen::Vector3d(-1.5, -std::numeric_limits<double>::infinity(), 0.25);
  b.values.time = Eigen::Vector3d(0.1, std::numeric_limits<double>::quiet_NaN(), 2.5);
  b.values.failed_runs = 1;
  j.batches.push_back(b);
  c.events.emplace_back("warm", j);
  c.events.emplace_back("cold", rel::RiskJournal{});
  const std::string bytes = rel::encode_risk_checkpoint(c);
  const rel::RiskCheckpoint r = rel::decode_risk_checkpoint(bytes, "cp");
  EXPECT_EQ(r.identity, c.identity);
  ASSERT_EQ(r.events.size(), 2u);
  EXPECT_EQ(r.events[0].first, "warm");
  EXPECT_EQ(r.events[1].first, "cold");
  const rel::JournalBatch& rb = r.events[0].second.batches.at(0);
  EXPECT_EQ(std::memcmp(rb.z.data(), b.z.data(), sizeof(double) * 6), 0);
  EXPECT_EQ(rb.values.g(1), -std::numeric_limits<double>::infinity());
  EXPECT_TRUE(std::isnan(rb.values.time(1)));
  EXPECT_EQ(rb.values.failed_runs, 1);

  const auto refused = [](const std::string& damaged, const std::string& expected) {
    try {
      rel::decode_risk_checkpoint(damaged, "cp");
      ADD_FAILURE() << "accepted: expected " << expected;
    } catch (const hps::uq::StateFileError& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  };
  refused("HPSSTATE" + bytes.substr(8), "not an hps risk checkpoint");
  refused(bytes.substr(0, bytes.size() - 3), "truncated or padded");
  std::string flipped = bytes;
  flipped[40] ^= 1;
  refused(flipped, "checksum mismatch");
  refused(bytes.substr(0, 10), "truncated");
}

TEST(RiskCheckpoint, IdentityNamesTheOptionsAndEvents) {
  rel::RiskOptions o;
  o.seed = 9;
  o.threads = 3;
  hps::uq::Event e;
  e.name = "warm";
  e.quantity = "T";
  e.level = 3.7;
  const hps::uq::StudyIdentity id = rel::risk_identity(o, {&e});
  const auto has = [&](const std::string& key, const std::string& value) {
    for (const auto& [k, v] : id) {
      if (k == key) return v == value;
    }
    return false;
  };
  EXPECT_TRUE(has("risk.seed", "9"));
  EXPECT_TRUE(has("risk.method", "auto"));
  EXPECT_TRUE(has("events.warm", "T above 3.7000000000000002 in [-inf, inf]"));
  for (const auto& [k, v] : id) EXPECT_NE(k, "risk.threads");  // the bits do not depend on it
  // Checked between instants, it is another event: a checkpoint of the
  // instants' estimate cannot resume it.
  e.check = hps::uq::EventCheck::Integration;
  const hps::uq::StudyIdentity between = rel::risk_identity(o, {&e});
  EXPECT_NE(hps::uq::identity_difference(id, between), "");
}

}  // namespace
