#include "hps/uq/reliability/risk_checkpoint.hpp"



#include "hps/uq/distribution/binary_codec.hpp"
#include "hps/uq/study/bounded_file.hpp"
#include "hps/version.hpp"

namespace hps::uq::reliability {
namespace {

constexpr char kMagic[8] = {'H', 'P', 'S', 'R', 'I', 'S', 'K', 'J'};

}  // namespace

StudyIdentity risk_identity(const RiskOptions& o, const std::vector<const Event*>& events) {
  StudyIdentity id = {
      {"hps.version", std::string(hps::version())},
      {"risk.method", risk_method_name(o.method)},
      {"risk.max_runs", std::to_string(o.max_runs)},
      {"risk.samples_per_level", std::to_string(o.samples_per_level)},
      {"risk.subset_chains", subset_chains_name(o.subset_chains)},
      {"risk.screen_spread_scale", exact_text(o.screen_spread_scale)},
      {"risk.screen_margin", exact_text(o.screen_margin)},
      {"risk.target_cov", exact_text(o.target_cov)},
      {"risk.confidence", exact_text(o.confidence)},
      {"risk.seed", std::to_string(o.seed)},
      {"risk.max_recorded_hits", std::to_string(o.max_recorded_hits)},
  };
  for (const Event* e : events) {
    id.emplace_back("events." + e->name, e->quantity + " " + direction_name(e->direction) + " " + exact_text(e->level) +
                                             " in [" + exact_text(e->window_start) + ", " + exact_text(e->window_end) + "]" +
                                             (e->check == EventCheck::Integration ? " on the integration grid" : ""));
  }
  return id;
}

std::string encode_risk_checkpoint(const RiskCheckpoint& c) {
  BinaryWriter w;
  w.u64(c.identity.size());
  for (const auto& [key, value] : c.identity) {
    w.string(key);
    w.string(value);
  }
  w.u64(c.events.size());
  for (const auto& [name, journal] : c.events) {
    w.string(name);
    w.u64(journal.batches.size());
    for (const JournalBatch& b : journal.batches) {
      w.matrix(b.z);
      w.vector(b.values.g);
      w.vector(b.values.time);
      w.i64(b.values.failed_runs);
    }
  }
  return frame_file(kMagic, kRiskCheckpointVersion, w.bytes());
}

RiskCheckpoint decode_risk_checkpoint(std::string_view bytes, const std::string& source) {
  const std::string_view payload = unframe_file(bytes, kMagic, kRiskCheckpointVersion, source, "risk checkpoint");

  BinaryReader r(payload, source);
  RiskCheckpoint c;
  c.identity.resize(r.count("identity entries", 16));
  for (auto& [key, value] : c.identity) {
    key = r.string("identity key");
    value = r.string("identity value");
  }
  c.events.resize(r.count("events", 16));
  for (auto& [name, journal] : c.events) {
    name = r.string("event name");
    journal.batches.resize(r.count("batches", 40));
    for (JournalBatch& b : journal.batches) {
      b.z = r.matrix("points");
      b.values.g = r.vector("limit-state values");
      b.values.time = r.vector("instants");
      b.values.failed_runs = r.i64("failed runs");
      if (b.values.g.size() != b.z.cols() || b.values.time.size() != b.z.cols() || b.values.failed_runs < 0 ||
          b.values.failed_runs > b.z.cols()) {
        r.fail("a batch whose values do not match its points");
      }
    }
  }
  if (r.left() != 0) r.fail("trailing bytes after the checkpoint");
  return c;
}

void write_risk_checkpoint(const std::string& path, const RiskCheckpoint& checkpoint) {
  write_file_atomically(path, encode_risk_checkpoint(checkpoint));
}

RiskCheckpoint read_risk_checkpoint(const std::string& path) {
  std::string bytes;
  try {
    bytes = read_bounded_file(path, kMaxStateFileBytes);
  } catch (const BoundedFileError& e) {
    throw StateFileError(path + ": " + e.what());
  }
  return decode_risk_checkpoint(bytes, path);
}

}  // namespace hps::uq::reliability
