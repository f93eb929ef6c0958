#pragma once

// What an interrupted `hps risk` leaves and `hps risk --resume` continues
// from: what identifies the estimates, and the journal of closed loops of
// each event estimated so far (risk_journal.hpp).

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "hps/uq/distribution/study_state.hpp"
#include "hps/uq/reliability/risk_journal.hpp"
#include "hps/uq/reliability/risk_study.hpp"
#include "hps/uq/study/event.hpp"

namespace hps::uq::reliability {

struct RiskCheckpoint {
  // The hps version, the options that change the numbers, the events and
  // what the caller adds (the program: the scenario's settings).
  StudyIdentity identity;
  std::vector<std::pair<std::string, RiskJournal>> events;  // by event name, in the order estimated
};

// The entries of the identity that come from the options and the events:
// "hps.version", "risk.<option>" for every option that changes a number
// (not threads), "events.<name>" for each event's definition.
StudyIdentity risk_identity(const RiskOptions& options, const std::vector<const Event*>& events);

// The file format: "HPSRISKJ", format version (u32), payload size (u64),
// payload, CRC-32 of the payload (u32); decoding checks all of them and
// every length inside before use, and throws StateFileError naming `source`.
inline constexpr std::uint32_t kRiskCheckpointVersion = 1;
std::string encode_risk_checkpoint(const RiskCheckpoint& checkpoint);
RiskCheckpoint decode_risk_checkpoint(std::string_view bytes, const std::string& source);

// Written atomically (write_file_atomically); read as a regular file of at
// most kMaxStateFileBytes, else StateFileError.
void write_risk_checkpoint(const std::string& path, const RiskCheckpoint& checkpoint);
RiskCheckpoint read_risk_checkpoint(const std::string& path);

}  // namespace hps::uq::reliability
