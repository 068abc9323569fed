// FileResultStore: ResultStore over DIR/results.journal (truth) and DIR/results.h5 (checkpoint).
#include "study/store/result_store.h"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <filesystem>
#include <optional>
#include <unordered_map>

#include "study/store/config_identity.h"
#include "study/store/file_io.h"
#include "study/store/journal.h"
#include "study/store/record_codec.h"
#include "study/store/sha256.h"
#include "study/store/store_contents.h"
#include "study/store/store_file.h"
#include "study/store/store_write_lock.h"

namespace interlock {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr const char* kStoreFileName = "results.h5";
constexpr const char* kJournalFileName = "results.journal";

struct StorePaths {
  std::string directory;
  std::string store;    // DIR/results.h5
  std::string journal;  // DIR/results.journal
};

StorePaths PathsIn(const std::string& directory) {
  std::error_code error;
  fs::path absolute = fs::absolute(directory, error);
  if (error) absolute = directory;
  absolute = absolute.lexically_normal();
  return {absolute.string(), (absolute / kStoreFileName).string(),
          (absolute / kJournalFileName).string()};
}

// Only a file that is there is removed: on a read-only file system unlink() of a missing file
// fails with EROFS, and "cannot remove results.h5.tmp" would hide the real problem.
void RemoveIfPresent(const std::string& path) {
  std::error_code error;
  if (!fs::exists(fs::symlink_status(path, error))) return;
  fs::remove(path, error);
  if (error) ThrowIoError("cannot remove " + path + ": ", error.value());
}

// A time series whose x and y differ in length is refused before anything is written.
void CheckSeries(const ReplicateResult& replicate) {
  for (const TimeSeries& series : replicate.series) {
    if (series.x.size() != series.y.size()) {
      throw StoreError("cannot store time series '" + series.name + "': x has " +
                       std::to_string(series.x.size()) + " values and y " +
                       std::to_string(series.y.size()));
    }
  }
}

class FileResultStore final : public ResultStore {
 public:
  FileResultStore(StorePaths paths, StoreContents contents, std::optional<JournalWriter> journal,
                  StoreOptions options)
      : paths_(std::move(paths)),
        contents_(std::move(contents)),
        journal_(std::move(journal)),
        options_(options),
        last_checkpoint_end_(Clock::now()) {
    for (std::size_t i = 0; i < contents_.evaluations.size(); ++i) {
      keys_.emplace(contents_.evaluations[i].Key(), i);
    }
    if (journal_) {
      const std::lock_guard lock(StoreWriteMutex());
      RegisterOpenStore(paths_.directory);
    }
  }

  ~FileResultStore() override {
    if (!journal_) return;
    const std::lock_guard lock(StoreWriteMutex());
    // A normal exit without Finish() (an error in the study) still leaves results.h5 current.
    if (dirty_) {
      try {
        Checkpoint();
      } catch (...) {
        // The journal holds everything; the next open rebuilds results.h5 from it.
      }
    }
    UnregisterOpenStore(paths_.directory);
  }

  const std::vector<EvaluationRecord>& evaluations() const override {
    return contents_.evaluations;
  }

  const EvaluationRecord* Find(const std::string& key) const override {
    const auto found = keys_.find(key);
    return found == keys_.end() ? nullptr : &contents_.evaluations[found->second];
  }

  const EvaluationRecord& Append(EvaluationRecord record) override {
    const std::lock_guard lock(StoreWriteMutex());
    JournalWriter& journal = Writable("append an evaluation");
    for (const ReplicateResult& replicate : record.replicates) CheckSeries(replicate);
    record.index = static_cast<std::int64_t>(contents_.evaluations.size());
    // Durable first; memory changes only once the record is safe in the journal.
    journal.Append(JournalRecordType::kEvaluation, EncodeEvaluation(record));
    std::string key = record.Key();
    std::erase_if(contents_.finished_replicates,
                  [&](const FinishedReplicate& finished) { return finished.evaluation_key == key; });
    keys_.emplace(std::move(key), contents_.evaluations.size());
    contents_.evaluations.push_back(std::move(record));
    contents_.finished.clear();
    dirty_ = true;
    MaybeCheckpoint();
    return contents_.evaluations.back();
  }

  void AppendReplicate(const FinishedReplicate& finished) override {
    const std::lock_guard lock(StoreWriteMutex());
    JournalWriter& journal = Writable("append a replicate");
    CheckSeries(finished.result);
    journal.Append(JournalRecordType::kReplicate, EncodeFinishedReplicate(finished));
    contents_.finished_replicates.push_back(finished);
  }

  const ReplicateResult* FindReplicate(const std::string& evaluation_key,
                                       std::size_t replicate) const override {
    // The last one stored wins (a replicate run again after a failed Append of its evaluation).
    for (auto it = contents_.finished_replicates.rbegin();
         it != contents_.finished_replicates.rend(); ++it) {
      if (it->evaluation_key == evaluation_key && it->replicate == replicate) return &it->result;
    }
    return nullptr;
  }

  void SetBest(std::int64_t evaluation_index) override {
    const std::lock_guard lock(StoreWriteMutex());
    JournalWriter& journal = Writable("set the best evaluation");
    if (evaluation_index < -1 ||
        evaluation_index >= static_cast<std::int64_t>(contents_.evaluations.size())) {
      throw StoreError("best evaluation index " + std::to_string(evaluation_index) +
                       " is not one of the " + std::to_string(contents_.evaluations.size()) +
                       " stored evaluations");
    }
    journal.Append(JournalRecordType::kBest, EncodeBest(evaluation_index));
    contents_.best_index = evaluation_index;
    dirty_ = true;
    MaybeCheckpoint();
  }

  void Finish(const std::string& finished_time) override {
    const std::lock_guard lock(StoreWriteMutex());
    JournalWriter& journal = Writable("finish the study");
    journal.Append(JournalRecordType::kFinish, EncodeFinish(finished_time));
    contents_.finished = finished_time;
    dirty_ = true;
    Checkpoint();
  }

  void Checkpoint() override {
    const std::lock_guard lock(StoreWriteMutex());
    JournalWriter& journal = Writable("write results.h5");
    const Clock::time_point start = Clock::now();
    try {
      journal.Sync();  // results.h5 never gets ahead of the journal on disk
      WriteStoreFileAtomically(paths_.store, contents_, options_.sync);
    } catch (const StoreError& error) {
      last_checkpoint_error_ = error.what();
      throw;
    }
    last_checkpoint_end_ = Clock::now();
    last_checkpoint_seconds_ = std::chrono::duration<double>(last_checkpoint_end_ - start).count();
    last_checkpoint_error_.clear();
    dirty_ = false;
  }

  std::string config_text() const override { return contents_.config_text; }
  std::string config_sha256() const override { return contents_.config_sha256; }
  std::string study_name() const override { return contents_.study_name; }
  Provenance provenance() const override { return contents_.EffectiveProvenance(); }
  std::vector<Provenance> sessions() const override { return contents_.sessions; }
  std::int64_t best_index() const override { return contents_.best_index; }
  bool finished() const override { return !contents_.finished.empty(); }
  std::string path() const override { return paths_.store; }
  std::string journal_path() const override { return paths_.journal; }
  std::string last_checkpoint_error() const override { return last_checkpoint_error_; }
  std::string open_note() const override { return open_note_; }
  void set_open_note(std::string note) { open_note_ = std::move(note); }

  // results.h5 lacks something the journal has (written at the next checkpoint or at close).
  void MarkDirty() { dirty_ = true; }

 private:
  JournalWriter& Writable(const char* what) {
    if (!journal_)
      throw StoreError("cannot " + std::string(what) + ": " + paths_.store +
                       " was opened read-only");
    return *journal_;
  }

  // Rewrites results.h5 when enough time has passed: at most every checkpoint_interval_s, and
  // at most checkpoint_max_fraction of the time (the rewrite cost grows with the store).
  void MaybeCheckpoint() {
    const double since = std::chrono::duration<double>(Clock::now() - last_checkpoint_end_).count();
    const double fraction = std::max(options_.checkpoint_max_fraction, 1e-6);
    const double wait =
        std::max(options_.checkpoint_interval_s, last_checkpoint_seconds_ / fraction);
    if (since < wait) return;
    try {
      Checkpoint();
    } catch (const StoreError&) {
      // Recorded in last_checkpoint_error_; the evaluation itself is durable in the journal.
      // Retry after the interval, not at once, so that a full disk does not slow every Append.
      last_checkpoint_end_ = Clock::now();
    }
  }

  StorePaths paths_;
  StoreContents contents_;
  std::optional<JournalWriter> journal_;  // empty when read-only
  StoreOptions options_;
  std::unordered_map<std::string, std::size_t> keys_;
  bool dirty_ = false;
  Clock::time_point last_checkpoint_end_;
  double last_checkpoint_seconds_ = 0.0;
  std::string last_checkpoint_error_;
  std::string open_note_;
};

std::unique_ptr<ResultStore> CreateNew(const StorePaths& paths, StoreContents contents,
                                       const StoreOptions& options) {
  JournalWriter journal = JournalWriter::Create(paths.journal, JournalRecordsOf(contents),
                                                options.sync, options.sync_max_fraction);
  auto store =
      std::make_unique<FileResultStore>(paths, std::move(contents), std::move(journal), options);
  try {
    store->Checkpoint();
  } catch (const StoreError&) {
    // Leave no half-made store behind to block the next kCreate.
    store.reset();
    std::error_code ignored;
    fs::remove(paths.journal, ignored);
    throw;
  }
  return store;
}

std::string Count(std::size_t n) {
  return std::to_string(n) + (n == 1 ? " evaluation" : " evaluations");
}

// The first evaluation of `shorter` that is not the same as `longer`'s of the same index (by
// EvaluationRecord::Key()); none when `shorter`'s history is a prefix of `longer`'s.
std::optional<std::size_t> FirstDisagreement(const StoreContents& shorter,
                                             const StoreContents& longer) {
  for (std::size_t i = 0; i < shorter.evaluations.size(); ++i) {
    if (i >= longer.evaluations.size() ||
        shorter.evaluations[i].Key() != longer.evaluations[i].Key()) {
      return i;
    }
  }
  return std::nullopt;
}

// What a directory holds, reconciled from its two files (the rules: result_store.h).
struct ExistingStore {
  StoreContents contents;
  std::optional<JournalScan> scan;  // the journal to append to; none: build it from contents
  bool store_current = false;       // results.h5 holds what `contents` holds
  std::string note;                 // what was repaired, one line for the user
};

// `writable`: the caller will append (kResume) and rebuilds the journal where it is short; else
// (report) nothing is written, and a journal of another study beside results.h5 is ignored.
ExistingStore LoadExisting(const StorePaths& paths, bool writable) {
  ExistingStore existing;
  const bool have_store = fs::exists(paths.store);
  if (!fs::exists(paths.journal)) {
    // results.h5 without its journal (copied, or the journal was deleted): rebuilt from it.
    existing.contents = ReadStoreFile(paths.store);
    return existing;
  }
  // A journal cut inside its header holds nothing results.h5 lacks, when results.h5 is there.
  JournalScan scan = ScanJournal(paths.journal, /*accept_cut_header=*/have_store);
  const std::string action = writable ? "rebuilt it from " : "reading ";
  if (scan.header_cut) {
    try {
      existing.contents = ReadStoreFile(paths.store);
    } catch (const StoreIoError&) {
      throw;
    } catch (const StoreError& error) {
      throw StoreError(paths.journal + " is cut short inside its header (" +
                       std::to_string(scan.file_size) + " bytes), and " + error.what() +
                       ": neither file holds the study; use --force to start over");
    }
    existing.note = "note: " + paths.journal + " was cut short (" +
                    std::to_string(scan.file_size) + " bytes, inside its header); " + action +
                    paths.store + " (" + Count(existing.contents.evaluations.size()) + ")";
    return existing;
  }
  StoreContents journal = ReplayJournal(scan, paths.journal);
  if (have_store) {
    StoreFileHeader header;
    try {
      header = ReadStoreFileHeader(paths.store);
    } catch (const StoreIoError&) {
      throw;
    } catch (const StoreError& error) {
      throw StoreError(std::string(error.what()) + "; delete it to rebuild it from " +
                       paths.journal + ", or use --force to start over");
    }
    const std::size_t logged = journal.evaluations.size();
    if (header.config_sha256 != journal.config_sha256) {
      // Writing: a leftover of a kForce interrupted between its two renames; the journal is the
      // new study and results.h5 is rebuilt. Reading: a journal of another study beside a
      // copied results.h5 is not this store's.
      if (!writable) {
        existing.contents = ReadStoreFile(paths.store);
        return existing;
      }
    } else if (header.evaluation_count > static_cast<std::int64_t>(logged)) {
      // The journal is short (cut by hand or by a tool): results.h5's history is longer. Take
      // it if the journal's is a prefix of it, never roll back to the shorter one.
      StoreContents stored = ReadStoreFile(paths.store);
      if (const std::optional<std::size_t> at = FirstDisagreement(journal, stored)) {
        throw StoreError(
            paths.directory + ": " + kJournalFileName + " (" + Count(logged) + ") and " +
            kStoreFileName + " (" + Count(stored.evaluations.size()) +
            ") disagree at evaluation " + std::to_string(*at) +
            ", so neither is a complete history: keep the file you trust, move the other out of "
            "the directory, and resume (either file alone rebuilds the other)");
      }
      // Replicates journaled for an evaluation results.h5 does not hold stay usable.
      std::unordered_map<std::string, bool> stored_keys;
      for (const EvaluationRecord& record : stored.evaluations) stored_keys[record.Key()] = true;
      for (const FinishedReplicate& finished : journal.finished_replicates) {
        if (!stored_keys.count(finished.evaluation_key)) {
          stored.finished_replicates.push_back(finished);
        }
      }
      existing.note = "note: " + paths.journal + " was short (" + Count(logged) + "; " +
                      kStoreFileName + " holds " + Count(stored.evaluations.size()) + "); " +
                      action + paths.store;
      existing.contents = std::move(stored);
      return existing;
    } else {
      existing.store_current = header.evaluation_count == static_cast<std::int64_t>(logged);
    }
  }
  existing.contents = std::move(journal);
  existing.scan = std::move(scan);
  return existing;
}

// Refuses a store of another study: another config, by content (whitespace and key order do
// not count), naming what changed.
void CheckSameStudy(const StorePaths& paths, const StoreContents& contents,
                    const std::string& config_text) {
  if (contents.config_sha256 == Sha256Hex(config_text) ||
      SameStudyConfig(contents.config_text, config_text)) {
    return;
  }
  throw StoreError(paths.directory + " holds another study's results ('" + contents.study_name +
                   "', " + Count(contents.evaluations.size()) +
                   "); the config differs at " +
                   DescribeConfigChange(contents.config_text, config_text) +
                   ". Choose another output directory, or use --force to discard the stored "
                   "results and start over");
}

std::unique_ptr<ResultStore> Resume(const StorePaths& paths, const std::string& config_text,
                                    const Provenance& provenance, const StoreOptions& options) {
  ExistingStore existing = LoadExisting(paths, /*writable=*/true);
  StoreContents& contents = existing.contents;
  CheckSameStudy(paths, contents, config_text);
  Provenance session = provenance;
  session.finished.clear();
  std::optional<JournalWriter> journal;
  if (existing.scan) {
    journal.emplace(JournalWriter::OpenForAppend(paths.journal, existing.scan->valid_size,
                                                 options.sync, options.sync_max_fraction));
    journal->Append(JournalRecordType::kSession, EncodeSession(session));
    contents.sessions.push_back(session);
  } else {
    // No journal, or a short one: rebuilt (atomically) from results.h5.
    contents.sessions.push_back(session);
    journal.emplace(JournalWriter::Create(paths.journal, JournalRecordsOf(contents), options.sync,
                                          options.sync_max_fraction));
  }
  contents.finished.clear();
  auto store =
      std::make_unique<FileResultStore>(paths, std::move(contents), std::move(journal), options);
  store->set_open_note(existing.note);
  // results.h5 is rebuilt at once when the journal is ahead of it (a killed study); when it is
  // current, only the new session is missing and the next checkpoint writes it.
  if (existing.store_current) {
    store->MarkDirty();
  } else {
    store->Checkpoint();
  }
  return store;
}

}  // namespace

bool ResultStore::Exists(const std::string& directory) {
  const StorePaths paths = PathsIn(directory);
  return fs::exists(paths.store) || fs::exists(paths.journal);
}

std::unique_ptr<ResultStore> ResultStore::Open(const std::string& directory,
                                               const std::string& config_text,
                                               const std::string& study_name,
                                               const Provenance& provenance, OpenMode mode,
                                               const StoreOptions& options) {
  // The whole open writes (temporary files, a rebuilt journal or results.h5): a stop signal
  // waits for it.
  const std::lock_guard lock(StoreWriteMutex());
  const StorePaths paths = PathsIn(directory);
  std::error_code error;
  fs::create_directories(paths.directory, error);
  if (error || !fs::is_directory(paths.directory)) {
    const std::string what = "cannot create the study directory " + paths.directory + ": ";
    // A file in the way is the user's --out; anything else is the file system's refusal.
    if (error && error.value() != ENOTDIR && error.value() != EEXIST) {
      ThrowIoError(what, error.value());
    }
    throw StoreError(what + (error ? error.message() : std::string("a file of that name exists")));
  }
  if (IsLockedByOther(paths.journal)) {
    throw StoreError(paths.directory +
                     " is in use: another running study (or store object) "
                     "is writing " +
                     paths.journal);
  }
  const bool exists = fs::exists(paths.store) || fs::exists(paths.journal);
  if (mode == OpenMode::kCreate && exists) {
    throw StoreError(paths.directory + " already holds a result store (" + kStoreFileName + ", " +
                     kJournalFileName + "); use --resume or --force");
  }
  // Leftovers of a writer killed while writing a temporary file.
  RemoveIfPresent(paths.store + ".tmp");
  RemoveIfPresent(paths.journal + ".tmp");
  if (mode == OpenMode::kResume && exists) return Resume(paths, config_text, provenance, options);

  if (mode == OpenMode::kForce) {
    RemoveIfPresent(paths.store);
    RemoveIfPresent(paths.journal);
  }
  StoreContents contents;
  contents.study_name = study_name;
  contents.config_text = config_text;
  contents.config_sha256 = Sha256Hex(config_text);
  Provenance session = provenance;
  session.finished.clear();
  contents.sessions.push_back(session);
  return CreateNew(paths, std::move(contents), options);
}

std::unique_ptr<ResultStore> ResultStore::OpenReadOnly(const std::string& path) {
  const StorePaths paths = fs::is_directory(path) ? PathsIn(path) : PathsIn(DirectoryOf(path));
  StorePaths file_paths = paths;
  if (!fs::is_directory(path)) file_paths.store = fs::absolute(path).lexically_normal().string();
  const bool have_store = fs::exists(file_paths.store);
  const bool have_journal = fs::exists(file_paths.journal);
  if (!have_store && !have_journal) throw StoreError(file_paths.store + " does not exist");
  ExistingStore existing = LoadExisting(file_paths, /*writable=*/false);
  auto store = std::make_unique<FileResultStore>(file_paths, std::move(existing.contents),
                                                 std::nullopt, StoreOptions{});
  store->set_open_note(existing.note);
  return store;
}

}  // namespace interlock
