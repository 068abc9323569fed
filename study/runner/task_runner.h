// TaskRunner: where the replicate runs of a study happen — in this process, or spread over MPI
// ranks (mpi_session.h). The study runner hands it every run of a batch (the points of a
// sweep or an initial design, the replicates of one search point) and gets the outcomes back
// in the same order, so results do not depend on where, or in which order, the runs finished.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "study/virtual_test/interface.h"

namespace interlock {

struct ReplicateTask {
  std::string test;            // virtual test name
  nlohmann::json parameters;   // the test's parameters at the design point
  std::uint64_t seed = 0;
};

// Called once per task as soon as its outcome is in, always on the thread that called Run()
// (so that the study can store finished evaluations while others still run).
using OutcomeCallback = std::function<void(std::size_t task, const TestOutcome& outcome)>;

class TaskRunner {
 public:
  virtual ~TaskRunner() = default;
  // Runs every task; `on_done` (may be empty) hears of each outcome as it arrives.
  virtual std::vector<TestOutcome> Run(const std::vector<ReplicateTask>& tasks,
                                       const OutcomeCallback& on_done) = 0;
  virtual int workers() const = 0;
};

// Runs a task here, timing it (TestOutcome::wall_seconds).
TestOutcome RunTask(const ReplicateTask& task);

// Runs every task in this process: one after the other, or `jobs` at a time on as many
// threads (each test run is independent and keeps no global state; give each a single engine
// thread, the cyclic test's default, so that jobs x threads stays within the cores).
class LocalTaskRunner : public TaskRunner {
 public:
  explicit LocalTaskRunner(int jobs = 1) : jobs_(jobs < 1 ? 1 : jobs) {}
  std::vector<TestOutcome> Run(const std::vector<ReplicateTask>& tasks,
                               const OutcomeCallback& on_done) override;
  int workers() const override { return jobs_; }

 private:
  int jobs_ = 1;
};

// Exact text forms (doubles round-trip), for sending tasks and outcomes between ranks.
nlohmann::json ToJson(const ReplicateTask& task);
ReplicateTask TaskFromJson(const nlohmann::json& j);
nlohmann::json ToJson(const TestOutcome& outcome);
TestOutcome OutcomeFromJson(const nlohmann::json& j);

}  // namespace interlock
