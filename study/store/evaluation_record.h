// EvaluationRecord: one finished evaluation of a study — a design point run with its
// replicates — as the result store keeps it.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace interlock {

enum class EvaluationStatus : std::int32_t {
  kOk = 0,
  kFailed = 1,  // the virtual test failed (numerical anomaly, infeasible specimen...); message says why
  kSkipped = 2,  // not run: the point violates a constraint known before running (message says which)
};

// A named time series of a replicate (rut against cycle, force against extension...).
struct TimeSeries {
  std::string name;        // "rut_vs_cycle"
  std::string x_label;     // "cycle"
  std::string y_label;     // "rut [m]"
  std::vector<double> x;
  std::vector<double> y;
};

struct ReplicateResult {
  std::uint64_t seed = 0;   // packing seed; replicate k uses seed(k) at every point (common random numbers)
  double value = 0.0;       // objective value of this replicate
  std::map<std::string, double> metrics;  // every metric the test reported
  std::vector<TimeSeries> series;
  double wall_seconds = 0.0;
  EvaluationStatus status = EvaluationStatus::kOk;
  std::string message;
};

struct EvaluationRecord {
  std::int64_t index = 0;            // 0, 1, 2 ... in the order evaluations finished
  std::string phase;                 // "design", "search", "confirm", "single"...
  std::vector<double> point;         // design variables in the order of the study's design
  std::vector<std::string> labels;   // categorical choices as text, "" for numeric variables
  std::vector<ReplicateResult> replicates;
  double objective = 0.0;            // mean over the replicates that succeeded (NaN if none)
  double std_dev = 0.0;              // sample standard deviation (0 for one replicate)
  double std_error = 0.0;            // std_dev / sqrt(n)
  EvaluationStatus status = EvaluationStatus::kOk;  // kFailed when no replicate succeeded
  std::string message;
  double wall_seconds = 0.0;
  // The test's options as its runs used them, every default filled in
  // (VirtualTest::ResolvedParameters), as compact JSON: what the reports read a run's settings
  // from. The same for every replicate (the seed is not an option). "" in a record written
  // before the store kept them. Not part of Key().
  std::string resolved_parameters;

  // Cache key: the point (bit-exact), the replicate seeds and the fidelity (confirmation
  // phases apart from screening ones). Re-running or resuming a study answers a finished
  // evaluation with the same key from the store instead of recomputing.
  std::string Key() const;
};

// A replicate that finished while the rest of its evaluation had not: journaled at once, so that
// a study stopped before the evaluation is complete does not run it again on resume (a
// replicate of a 500-cycle plate test is most of an hour).
struct FinishedReplicate {
  std::string evaluation_key;  // EvaluationRecord::Key() of its evaluation
  std::uint64_t replicate = 0;  // its position in EvaluationRecord::replicates
  ReplicateResult result;
};

// "confirm" and "reference…": the phases an optimize study's confirmation stage runs at its own
// fidelity (StudySpec::confirm).
bool IsConfirmationPhase(const std::string& phase);

// Fills objective, std_dev, std_error and status from the replicates.
void SummarizeReplicates(EvaluationRecord& record);

}  // namespace interlock
