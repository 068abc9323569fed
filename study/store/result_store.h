// ResultStore: the study's results.h5, crash-safe and resumable.
//
// Files in the study directory DIR (layout in detail: docs/results-layout.md):
//   DIR/results.journal  append-only log, the source of truth: one checksummed record per
//                        finished evaluation (and per session start, best point, finish, and
//                        per replicate that finished before the rest of its evaluation),
//                        each written with one pwrite() before Append returns, and synced to
//                        disk (fdatasync) as StoreOptions says
//   DIR/results.h5       the readable store, rebuilt from memory into results.h5.tmp and renamed
//                        over results.h5 at checkpoints (at most about once a second, and so
//                        that rewriting costs at most ~10% of the run; always at Finish, and
//                        at Open when the journal is ahead of it), so it is always a complete
//                        file, at most one checkpoint behind the journal
//
// results.h5:
//   /                    attributes: format = "interlock-results", format_version (1),
//                        study_name, config_sha256, program_version, git_revision, build_type,
//                        threads, mpi_ranks, host, started, finished ("" while running), seeds,
//                        evaluation_count, best_index (-1 if none)
//   /config              the verbatim config text (scalar string dataset)
//   /sessions/NNNNNN     provenance attributes of each run (the first, then each resume)
//   /evaluations/NNNNNN  one group per finished evaluation, attributes index, phase, objective,
//                        std_dev, std_error, status (0 ok, 1 failed), message, wall_seconds,
//                        key, replicate_count; datasets point, labels, replicate_seeds,
//                        replicate_values, replicate_status, replicate_wall_seconds; and per
//                        replicate r a group replicate_R (attributes seed, value, status,
//                        message, wall_seconds; group metrics with one attribute per metric;
//                        group series with one (n, 2) dataset [x, y] per time series, attributes
//                        name, x_label, y_label, deflate-compressed from 1,024 rows; either group
//                        absent when empty)
//   /table               one column per summary field over all evaluations (index, phase,
//                        objective, std_dev, std_error, status, wall_seconds)
//   /summary             the same plus each design variable by name and each metric's mean
//                        over the replicates that succeeded, one column each (absent in older
//                        stores; docs/results-layout.md)
//   /best                attributes and point/labels datasets of the best evaluation (absent
//                        while there is none)
//   bytes 0-511          an HDF5 user block (skipped by HDF5 tools) sealing the file's length
//                        and CRC-32, checked before HDF5 parses the file (store_seal.h)
//
// Crash safety: Append() makes the evaluation durable (journal record written; synced, see
// StoreOptions) before it returns. A study killed at any moment (kill -9) leaves the journal with
// whole records plus at most one torn last record, which the next open ignores and cuts off, and a
// results.h5 that is the previous or the next complete checkpoint (rename is atomic); opening
// with kResume rebuilds results.h5 from the journal. Nothing finished is lost or duplicated.
//
// A corrupt file or a file that is not an Interlock store is a StoreError naming the path,
// never a crash. A failed write (full disk, unwritable directory) is a StoreError and leaves
// what was stored before intact.
//
// Journal vs results.h5: the journal is the truth, but when it holds fewer evaluations than
// results.h5 (cut short by hand or by a tool, or cut inside its header) and its evaluations are a
// prefix of results.h5's, results.h5's longer history is taken and the journal is rebuilt from
// it (open_note() says so); when the two disagree, Open refuses and says which file holds what.
// Nothing is ever rolled back silently.
//
// Not thread-safe: the study runner calls one store from one thread. Every write also holds the
// process-wide StoreWriteMutex() (store_write_lock.h), so that a signal thread can wait for the
// write in progress to end before the process exits. References returned by
// evaluations(), Find() and Append() stay valid until the next Append().
#pragma once

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "study/store/evaluation_record.h"

namespace interlock {

// A store that cannot be used as it is: not a store, damaged, another study's, or refused by the
// open mode. The CLI reports it as bad input (exit status 2) unless it is a StoreIoError.
class StoreError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A StoreError caused by the file system, not by what the user gave: a full disk, a read-only
// file system, a directory without permission, a failed read or sync. The CLI reports it as a
// run failure (exit status 1). error_number() is the errno (0 if none was known).
class StoreIoError : public StoreError {
 public:
  StoreIoError(const std::string& what, int error_number)
      : StoreError(what), error_number_(error_number) {}
  int error_number() const { return error_number_; }

 private:
  int error_number_ = 0;
};

struct Provenance {
  std::string program_version;
  std::string git_revision;
  std::string build_type;
  int threads = 1;
  int mpi_ranks = 1;
  std::string host;
  std::string started;   // ISO 8601 UTC
  std::string finished;  // "" while the study runs
  std::vector<std::uint64_t> seeds;
};

enum class OpenMode {
  // New study: refuse if DIR already holds a store (StoreError says to use --resume or --force).
  kCreate,
  // Continue: the stored config must be the same study, else StoreError naming the JSON
  // pointers that differ; a DIR without a store starts the study afresh. "The same" is the same
  // canonical content (config_identity.h): whitespace and key order do not matter.
  kResume,
  // Replace whatever is there.
  kForce,
};

struct StoreOptions {
  // fdatasync() journal records and fsync() each results.h5 before renaming it, so that a
  // power loss loses nothing either. A process crash or kill -9 loses nothing even without it.
  bool sync = true;
  // A sync costs 0.2-4 ms: each record is synced unless that would take more than this
  // fraction of the time; then (fast analytic objectives) syncs are spaced out, and a power
  // loss may lose the last few tens of milliseconds of evaluations (never a kill -9).
  double sync_max_fraction = 0.1;
  // results.h5 is rewritten at most every checkpoint_interval_s seconds [s] ...
  double checkpoint_interval_s = 1.0;
  // ... and at most this fraction of the time (a store of 100,000 evaluations takes seconds to
  // rewrite; the interval grows with it so the store never dominates a fast study).
  double checkpoint_max_fraction = 0.1;
};

class ResultStore {
 public:
  // Opens DIR/results.h5 for a study whose config text is `config_text`.
  static std::unique_ptr<ResultStore> Open(const std::string& directory,
                                           const std::string& config_text,
                                           const std::string& study_name,
                                           const Provenance& provenance, OpenMode mode,
                                           const StoreOptions& options = {});
  // Opens an existing store read-only (for `interlock report`). PATH is results.h5 or its
  // directory; when the study's journal lies beside it (a study still running, or killed),
  // the evaluations come from the journal, which is never behind results.h5 -- unless the
  // journal was cut short (truncated, or inside its header): then results.h5's longer history
  // is read and open_note() says so.
  static std::unique_ptr<ResultStore> OpenReadOnly(const std::string& path);
  // Whether DIR holds a store (results.h5 or results.journal).
  static bool Exists(const std::string& directory);

  virtual ~ResultStore() = default;

  // Evaluations already finished (after kResume, or read-only).
  virtual const std::vector<EvaluationRecord>& evaluations() const = 0;
  // Finds a finished evaluation by EvaluationRecord::Key(); nullptr if none (the first one if
  // the same key was appended twice).
  virtual const EvaluationRecord* Find(const std::string& key) const = 0;

  // Stores one finished evaluation durably before returning (index is assigned here). Throws
  // StoreError (and stores nothing) if the journal cannot be written or the record is
  // malformed (a time series whose x and y differ in length). A failed results.h5 checkpoint
  // does not throw here (the evaluation is safe in the journal): it is retried at the next
  // checkpoint, reported by last_checkpoint_error(), and thrown by Finish().
  virtual const EvaluationRecord& Append(EvaluationRecord record) = 0;
  // Stores one replicate of an evaluation that is not complete yet, durably (in the journal
  // only: results.h5 holds whole evaluations), so that a study stopped before the evaluation is
  // complete does not run that replicate again. Append of its evaluation supersedes it.
  virtual void AppendReplicate(const FinishedReplicate& finished) = 0;
  // A replicate stored by AppendReplicate (in this or an earlier session) whose evaluation is
  // not stored yet; nullptr if none.
  virtual const ReplicateResult* FindReplicate(const std::string& evaluation_key,
                                               std::size_t replicate) const = 0;
  virtual void SetBest(std::int64_t evaluation_index) = 0;
  // Marks the study finished (provenance.finished) and writes everything out.
  virtual void Finish(const std::string& finished_time) = 0;
  // Rewrites results.h5 now (StoreError on failure).
  virtual void Checkpoint() = 0;

  virtual std::string config_text() const = 0;
  virtual std::string config_sha256() const = 0;
  virtual std::string study_name() const = 0;
  // The study's provenance: the latest session's, `started` of the first session.
  virtual Provenance provenance() const = 0;
  // Every session: the first run, then one per resume.
  virtual std::vector<Provenance> sessions() const = 0;
  virtual std::int64_t best_index() const = 0;  // -1 if none
  virtual bool finished() const = 0;
  virtual std::string path() const = 0;                   // DIR/results.h5
  virtual std::string journal_path() const = 0;           // DIR/results.journal
  virtual std::string last_checkpoint_error() const = 0;  // "" if the last checkpoint worked
  // One line for the user when Open found something to repair and repaired it (a journal cut
  // short, rebuilt from the longer results.h5); "" otherwise.
  virtual std::string open_note() const = 0;
};

}  // namespace interlock
