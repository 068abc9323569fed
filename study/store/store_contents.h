// StoreContents: everything a result store holds, in memory. The journal replays into it, the
// HDF5 writer writes it out whole, the HDF5 reader reads it back; ResultStore owns one.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "study/store/evaluation_record.h"
#include "study/store/result_store.h"

namespace interlock {

inline constexpr const char* kStoreFormat = "interlock-results";
inline constexpr std::int64_t kStoreFormatVersion = 1;

struct StoreContents {
  std::string study_name;
  std::string config_text;
  std::string config_sha256;
  // One entry per time the study was opened for writing (the first run, then each resume), so
  // that a study resumed on another machine or build keeps the record of both.
  std::vector<Provenance> sessions;
  std::vector<EvaluationRecord> evaluations;
  // Replicates that finished before their evaluation did (kept in the journal only; results.h5
  // holds whole evaluations). Those whose evaluation is stored are dropped on replay.
  std::vector<FinishedReplicate> finished_replicates;
  std::int64_t best_index = -1;
  std::string finished;  // ISO 8601 UTC of Finish(); "" while the study runs

  // The provenance of the study as a whole: the latest session's, started when the first
  // session started, finished when the study finished.
  Provenance EffectiveProvenance() const;
};

}  // namespace interlock
