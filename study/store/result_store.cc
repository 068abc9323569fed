// FileResultStore: ResultStore over DIR/results.journal (truth) and DIR/results.h5 (checkpoint).
#include "study/store/result_store.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <optional>
#include <unordered_map>

#include "study/store/file_io.h"
#include "study/store/journal.h"
#include "study/store/record_codec.h"
#include "study/store/sha256.h"
#include "study/store/store_contents.h"
#include "study/store/store_file.h"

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

void RemoveIfPresent(const std::string& path) {
  std::error_code error;
  fs::remove(path, error);
  if (error) throw StoreError("cannot remove " + path + ": " + error.message());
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
  }

  ~FileResultStore() override {
    // A normal exit without Finish() (an error in the study) still leaves results.h5 current.
    if (journal_ && dirty_) {
      try {
        Checkpoint();
      } catch (...) {
        // The journal holds everything; the next open rebuilds results.h5 from it.
      }
    }
  }

  const std::vector<EvaluationRecord>& evaluations() const override {
    return contents_.evaluations;
  }

  const EvaluationRecord* Find(const std::string& key) const override {
    const auto found = keys_.find(key);
    return found == keys_.end() ? nullptr : &contents_.evaluations[found->second];
  }

  const EvaluationRecord& Append(EvaluationRecord record) override {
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
    JournalWriter& journal = Writable("finish the study");
    journal.Append(JournalRecordType::kFinish, EncodeFinish(finished_time));
    contents_.finished = finished_time;
    dirty_ = true;
    Checkpoint();
  }

  void Checkpoint() override {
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

// The journal's contents, checked against results.h5 beside it: a results.h5 that is not an
// Interlock store (or is damaged) is refused rather than overwritten; one of another config is
// a leftover of a kForce interrupted between its two renames and is rebuilt.
StoreContents LoadFromJournal(const StorePaths& paths, JournalScan& scan, bool& store_current) {
  scan = ScanJournal(paths.journal);
  StoreContents contents = ReplayJournal(scan, paths.journal);
  store_current = false;
  if (fs::exists(paths.store)) {
    try {
      const StoreFileHeader header = ReadStoreFileHeader(paths.store);
      store_current =
          header.config_sha256 == contents.config_sha256 &&
          header.evaluation_count == static_cast<std::int64_t>(contents.evaluations.size());
    } catch (const StoreError& error) {
      throw StoreError(std::string(error.what()) + "; delete it to rebuild it from " +
                       paths.journal + ", or use --force to start over");
    }
  }
  return contents;
}

std::unique_ptr<ResultStore> Resume(const StorePaths& paths, const std::string& config_sha256,
                                    const Provenance& provenance, const StoreOptions& options) {
  StoreContents contents;
  std::optional<JournalWriter> journal;
  Provenance session = provenance;
  session.finished.clear();
  // results.h5 is rebuilt at once when the journal is ahead of it (a killed study); when it is
  // current, only the new session is missing and the next checkpoint writes it.
  bool store_current = false;
  if (fs::exists(paths.journal)) {
    JournalScan scan;
    contents = LoadFromJournal(paths, scan, store_current);
    if (contents.config_sha256 != config_sha256) {
      throw StoreError(paths.directory + " holds another study's results (config_sha256 " +
                       contents.config_sha256 + ", this config " + config_sha256 +
                       "); use --force to replace them or choose another output directory");
    }
    journal.emplace(JournalWriter::OpenForAppend(paths.journal, scan.valid_size, options.sync,
                                                 options.sync_max_fraction));
    journal->Append(JournalRecordType::kSession, EncodeSession(session));
    contents.sessions.push_back(session);
  } else {
    // results.h5 without its journal (copied, or the journal was deleted): rebuild the journal.
    contents = ReadStoreFile(paths.store);
    if (contents.config_sha256 != config_sha256) {
      throw StoreError(paths.directory + " holds another study's results (config_sha256 " +
                       contents.config_sha256 + ", this config " + config_sha256 +
                       "); use --force to replace them or choose another output directory");
    }
    contents.sessions.push_back(session);
    journal.emplace(JournalWriter::Create(paths.journal, JournalRecordsOf(contents), options.sync,
                                          options.sync_max_fraction));
  }
  contents.finished.clear();
  auto store =
      std::make_unique<FileResultStore>(paths, std::move(contents), std::move(journal), options);
  if (store_current) {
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
  const StorePaths paths = PathsIn(directory);
  std::error_code error;
  fs::create_directories(paths.directory, error);
  if (error || !fs::is_directory(paths.directory)) {
    throw StoreError("cannot create the study directory " + paths.directory + ": " +
                     (error ? error.message() : std::string("a file of that name exists")));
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
  const std::string config_sha256 = Sha256Hex(config_text);
  // Leftovers of a writer killed while writing a temporary file.
  RemoveIfPresent(paths.store + ".tmp");
  RemoveIfPresent(paths.journal + ".tmp");
  if (mode == OpenMode::kResume && exists) return Resume(paths, config_sha256, provenance, options);

  if (mode == OpenMode::kForce) {
    RemoveIfPresent(paths.store);
    RemoveIfPresent(paths.journal);
  }
  StoreContents contents;
  contents.study_name = study_name;
  contents.config_text = config_text;
  contents.config_sha256 = config_sha256;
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

  StoreContents contents;
  if (have_journal) {
    contents = ReplayJournal(ScanJournal(file_paths.journal), file_paths.journal);
    // A journal of another study next to a copied results.h5 is not this store's.
    if (have_store &&
        ReadStoreFileHeader(file_paths.store).config_sha256 != contents.config_sha256) {
      contents = ReadStoreFile(file_paths.store);
    }
  } else {
    contents = ReadStoreFile(file_paths.store);
  }
  return std::make_unique<FileResultStore>(file_paths, std::move(contents), std::nullopt,
                                           StoreOptions{});
}

}  // namespace interlock
