// Binary encoding of the store's records for the journal: exact (doubles by their bits, so
// NaN objectives and -0.0 survive), little-endian, length-prefixed strings and vectors.
//
// Decoding is bounds-checked and throws StoreError on malformed input; the journal only hands
// it payloads whose checksum matched, so that means a bug or a foreign file, not a torn write.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "study/store/evaluation_record.h"
#include "study/store/journal.h"
#include "study/store/result_store.h"
#include "study/store/store_contents.h"

namespace interlock {

class ByteWriter {
 public:
  void PutU32(std::uint32_t value);
  void PutU64(std::uint64_t value);
  void PutI64(std::int64_t value) { PutU64(static_cast<std::uint64_t>(value)); }
  void PutF64(double value);
  void PutString(std::string_view value);
  const std::string& bytes() const { return bytes_; }
  std::string& bytes() { return bytes_; }

 private:
  std::string bytes_;
};

class ByteReader {
 public:
  explicit ByteReader(std::string_view bytes) : bytes_(bytes) {}
  std::uint32_t GetU32();
  std::uint64_t GetU64();
  std::int64_t GetI64() { return static_cast<std::int64_t>(GetU64()); }
  double GetF64();
  std::string GetString();
  // A count of elements that each take at least `min_element_bytes`: refuses counts the rest of
  // the payload cannot hold, so that a bad count cannot make us allocate gigabytes.
  std::size_t GetCount(std::size_t min_element_bytes);
  bool AtEnd() const { return position_ == bytes_.size(); }

 private:
  void Need(std::size_t size) const;
  std::string_view bytes_;
  std::size_t position_ = 0;
};

void EncodeProvenance(const Provenance& provenance, ByteWriter& writer);
Provenance DecodeProvenance(ByteReader& reader);
void EncodeEvaluation(const EvaluationRecord& record, ByteWriter& writer);
EvaluationRecord DecodeEvaluation(ByteReader& reader);
void EncodeReplicate(const ReplicateResult& replicate, ByteWriter& writer);
ReplicateResult DecodeReplicate(ByteReader& reader);

// The journal's records for a store: the header (format, config, its hash, study name), then
// what `contents` already holds (sessions, evaluations, best, finished), for a journal rebuilt
// from results.h5.
std::vector<JournalRecord> JournalRecordsOf(const StoreContents& contents);
std::string EncodeJournalHeader(const StoreContents& contents);
std::string EncodeSession(const Provenance& provenance);
std::string EncodeEvaluation(const EvaluationRecord& record);
std::string EncodeFinishedReplicate(const FinishedReplicate& finished);
std::string EncodeBest(std::int64_t best_index);
std::string EncodeFinish(const std::string& finished_time);

// Replays a journal into the contents it describes. StoreError naming `path` if a record is
// malformed or out of order (an evaluation whose index is not the next one).
// Finished replicates of evaluations the journal also stores whole are dropped.
StoreContents ReplayJournal(const JournalScan& scan, const std::string& path);

// Drops the finished replicates whose evaluation `contents` holds.
void DropStoredReplicates(StoreContents& contents);

}  // namespace interlock
