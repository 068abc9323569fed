// MpiSession: MPI for a study's independent runs (sweep points, initial designs, replicates).
//
// Under `mpirun -np N interlock run CONFIG`, rank 0 runs the study as always and owns the store;
// ranks 1..N-1 are workers that run the replicate tasks rank 0 sends them (dynamic scheduling,
// one task at a time per worker) and send back the outcomes. Results equal a serial run's: the
// same seeds, and records stored in the same order. Rank 0 only coordinates, so N ranks give
// N-1 workers. Without mpirun (no launcher variables in the environment) MPI is not
// initialized at all: no start-up cost, and a build without MPI runs the same way.
#pragma once

#include <memory>

#include "study/runner/task_runner.h"

namespace interlock {

class MpiSession {
 public:
  // Initializes MPI only when started by an MPI launcher.
  MpiSession(int& argc, char**& argv);
  // Rank 0 tells the workers to stop; then MPI_Finalize.
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  bool active() const { return active_; }
  int rank() const { return rank_; }
  int size() const { return size_; }

  // Workers (rank > 0): run tasks until rank 0 says stop.
  void ServeTasks();
  // Rank 0 with workers: a TaskRunner that spreads tasks over them; nullptr otherwise.
  std::unique_ptr<TaskRunner> MakeTaskRunner();

  static bool CompiledWithMpi();

 private:
  bool active_ = false;
  int rank_ = 0;
  int size_ = 1;
};

}  // namespace interlock
