#include "hps/uq/reliability/risk_checkpoint.hpp"

#include <cstdio>
#include <cstring>

#include <boost/crc.hpp>

#include "hps/uq/distribution/binary_codec.hpp"
#include "hps/uq/study/bounded_file.hpp"
#include "hps/version.hpp"

namespace hps::uq::reliability {
namespace {

constexpr char kMagic[8] = {'H', 'P', 'S', 'R', 'I', 'S', 'K', 'J'};
constexpr std::size_t kHeaderBytes = sizeof kMagic + 4 + 8;

std::string exact(double v) {
  char text[40];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

std::uint32_t crc32(std::string_view bytes) {
  boost::crc_32_type crc;
  crc.process_bytes(bytes.data(), bytes.size());
  return crc.checksum();
}

}  // namespace

StudyIdentity risk_identity(const RiskOptions& o, const std::vector<const Event*>& events) {
  StudyIdentity id = {
      {"hps.version", std::string(hps::version())},
      {"risk.method", risk_method_name(o.method)},
      {"risk.max_runs", std::to_string(o.max_runs)},
      {"risk.samples_per_level", std::to_string(o.samples_per_level)},
      {"risk.target_cov", exact(o.target_cov)},
      {"risk.confidence", exact(o.confidence)},
      {"risk.seed", std::to_string(o.seed)},
      {"risk.max_recorded_hits", std::to_string(o.max_recorded_hits)},
  };
  for (const Event* e : events) {
    id.emplace_back("events." + e->name, e->quantity + " " + direction_name(e->direction) + " " + exact(e->level) +
                                             " in [" + exact(e->window_start) + ", " + exact(e->window_end) + "]");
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
  const std::string& payload = w.bytes();
  BinaryWriter sizes;
  sizes.u32(kRiskCheckpointVersion);
  sizes.u64(payload.size());
  BinaryWriter tail;
  tail.u32(crc32(payload));
  std::string out(kMagic, sizeof kMagic);
  out += sizes.bytes();
  out += payload;
  out += tail.bytes();
  return out;
}

RiskCheckpoint decode_risk_checkpoint(std::string_view bytes, const std::string& source) {
  if (bytes.size() < sizeof kMagic || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0) {
    throw StateFileError(source + ": not an hps risk checkpoint");
  }
  if (bytes.size() < kHeaderBytes + 4) throw StateFileError(source + ": truncated (" + std::to_string(bytes.size()) + " bytes)");
  BinaryReader header(bytes.substr(sizeof kMagic, 12), source);
  const std::uint32_t format = header.u32("format version");
  if (format != kRiskCheckpointVersion) {
    throw StateFileError(source + ": format version " + std::to_string(format) + ", this hps reads version " +
                         std::to_string(kRiskCheckpointVersion));
  }
  const std::uint64_t size = header.u64("payload size");
  if (size != bytes.size() - kHeaderBytes - 4) {
    throw StateFileError(source + ": truncated or padded: the header announces " + std::to_string(size) +
                         " bytes, the file holds " + std::to_string(bytes.size() - kHeaderBytes - 4));
  }
  const std::string_view payload = bytes.substr(kHeaderBytes, size);
  BinaryReader tail(bytes.substr(kHeaderBytes + size), source);
  if (tail.u32("checksum") != crc32(payload)) throw StateFileError(source + ": corrupted (checksum mismatch)");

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
