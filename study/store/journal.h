// Journal: the store's append-only log (DIR/results.journal), the source of truth from which
// results.h5 is (re)built.
//
// Why a journal: an HDF5 file whose writer dies in the middle of an update can be left
// unreadable, and HDF5 cannot append crash-safely. A journal record is instead written with one
// pwrite() at the end of the file (and fdatasync()ed, see Append): a process killed at any moment
// leaves either the whole record or a torn prefix of it, which the next scan recognises (the record
// runs past the end of the file, or its checksum fails with nothing but zeros after it) and
// ignores; a writer opening the journal cuts the torn tail off before appending. A record that
// fails its checksums with data after it is damage, not a tear, and is refused.
//
// Record: magic "ILJ1" (u32), type (u32), payload length (u64), CRC-32 of type and length
// (u32), CRC-32 of the payload (u32), payload. Little-endian. The first record is always the
// header.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace interlock {

enum class JournalRecordType : std::uint32_t {
  kHeader = 1,      // format, config text and hash, study name
  kSession = 2,     // a Provenance: the study was opened for writing
  kEvaluation = 3,  // an EvaluationRecord
  kBest = 4,        // best index (i64)
  kFinish = 5,      // finished time (string)
  kReplicate = 6,   // a FinishedReplicate of an evaluation not yet stored (journal format 2)
};

struct JournalRecord {
  JournalRecordType type = JournalRecordType::kHeader;
  std::string payload;
};

struct JournalScan {
  std::vector<JournalRecord> records;
  std::uint64_t valid_size = 0;  // bytes of whole records; a torn tail, if any, starts here
  std::uint64_t file_size = 0;
  // The file ends inside its first record (empty, or cut inside the header): no records. Only
  // set when ScanJournal is asked to accept it; the store then rebuilds from results.h5.
  bool header_cut = false;
};

// Reads every whole record of PATH, ignoring a torn tail. StoreError naming the path if PATH
// cannot be read, is not a journal, or is damaged before its last record; also if it ends
// inside its first record, unless `accept_cut_header` (then header_cut and no records).
JournalScan ScanJournal(const std::string& path, bool accept_cut_header = false);

class JournalWriter {
 public:
  // Creates (or replaces) PATH holding `records` (the first a header), atomically: written to
  // PATH.tmp, synced and renamed, so that a journal that exists always has a whole header.
  static JournalWriter Create(const std::string& path, const std::vector<JournalRecord>& records,
                              bool sync, double sync_max_fraction);
  // Opens PATH to append after its first `valid_size` bytes, truncating a torn tail.
  static JournalWriter OpenForAppend(const std::string& path, std::uint64_t valid_size, bool sync,
                                     double sync_max_fraction);

  JournalWriter(JournalWriter&& other) noexcept;
  JournalWriter& operator=(JournalWriter&& other) noexcept;
  JournalWriter(const JournalWriter&) = delete;
  JournalWriter& operator=(const JournalWriter&) = delete;
  ~JournalWriter();

  // Appends one record with a single pwrite(). Once pwrite() has returned, the record survives
  // the death of this process (it is in the kernel's page cache). If syncing, it is then also
  // fdatasync()ed, so that it survives a power loss, except when records come faster than
  // syncs: syncing is then limited to sync_max_fraction of the time (a sync costs 0.2-4 ms;
  // a DEM evaluation takes minutes, an analytic one microseconds), and a power loss can lose
  // the records of the last few tens of milliseconds. On failure (full disk...) the file is
  // cut back to its previous size and StoreError is thrown: the journal holds what it held.
  void Append(JournalRecordType type, std::string_view payload);
  // fdatasync()s records appended since the last sync (if syncing). StoreError on failure.
  void Sync();

  const std::string& path() const { return path_; }
  std::uint64_t size() const { return size_; }

 private:
  JournalWriter(std::string path, int fd, std::uint64_t size, bool sync, double sync_max_fraction);
  int SyncNow();  // 0 or errno
  static void Lock(int fd, const std::string& path);

  std::string path_;
  int fd_ = -1;
  std::uint64_t size_ = 0;
  bool sync_ = true;
  double sync_max_fraction_ = 0.1;
  bool unsynced_ = false;  // records written since the last fdatasync
  std::chrono::steady_clock::time_point last_sync_end_;
  double last_sync_seconds_ = 0.0;  // duration of the last fdatasync [s]
};

// The whole framed record, as Append writes it (exposed for tests that simulate torn writes).
std::string FrameJournalRecord(JournalRecordType type, std::string_view payload);

}  // namespace interlock
