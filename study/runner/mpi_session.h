// MpiSession: MPI for a study's independent runs (sweep points, initial designs, replicates).
//
// Under `mpirun -np N interlock run CONFIG`, rank 0 runs the study as always and owns the store;
// ranks 1..N-1 are workers that run the replicate tasks rank 0 sends them (dynamic scheduling,
// one task at a time per worker) and send back the outcomes. Results equal a serial run's: the
// same seeds, and records stored in the same order. Rank 0 only coordinates, so N ranks give
// N-1 workers. Without mpirun (no launcher variables in the environment) MPI is not
// initialized at all: no start-up cost, and a build without MPI runs the same way.
//
// A worker that is stopped (SIGSTOP, a suspended job) or hung must not hang the study forever.
// A worker runs its task on a thread of its own while its main thread, the only one that calls
// MPI (MPI_THREAD_FUNNELED), sends rank 0 a heartbeat every MpiOptions::heartbeat_interval_s
// until the result goes. Rank 0 notes when it last heard from each busy worker; one silent for
// longer than worker_timeout_s, or a task running longer than task_deadline_s, ends the study:
// Run() throws WorkerLostError, with one line naming the rank, the silence and the task, once
// every outcome already in has reached the store (the evaluator journals each as it arrives);
// the CLI prints it and calls AbortJob(1), which ends every rank with MPI_Abort (a stopped rank
// cannot finalize, so MPI_Finalize would wait for it forever). `interlock run CONFIG --resume`,
// serial or under mpirun, then runs only what was not finished, to a serial run's results.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>

#include "study/runner/task_runner.h"

namespace interlock {

// How rank 0 tells a lost worker from a slow one.
struct MpiOptions {
  // A busy worker that sends nothing (no heartbeat, no result) for this long [s] is taken for
  // stopped or hung; 0: wait forever. Heartbeats come from the worker's main thread, which does
  // nothing else, so they do not slow down as a run grows long: a DEM run of hours beats as
  // often as an analytic one of milliseconds, and one default serves both. 60 s is 30 missed
  // heartbeats, which rides out a loaded node's scheduling delays and paging stalls, while a
  // stopped rank costs a minute instead of the whole allocation.
  double worker_timeout_s = 60.0;
  // A task running longer than this [s], heartbeats or not, ends the study too (a run that is
  // stuck, not its worker); 0: no deadline. There is no default: the tests' `estimated_cost`
  // ranks runs (the cyclic test's is particles per time step), it is not a time, and DEM run
  // times differ by orders of magnitude between designs.
  double task_deadline_s = 0.0;
  // How often a worker reports while its task runs [s]; at most a quarter of worker_timeout_s,
  // so that a short timeout still sees several heartbeats.
  double heartbeat_interval_s = 2.0;
};

// A worker went silent or a task outlived its deadline: the study cannot go on. what() is the
// one line to print: the rank, how long it was silent, the task, and to resume.
class WorkerLostError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class MpiSession {
 public:
  // Initializes MPI only when started by an MPI launcher.
  MpiSession(int& argc, char**& argv);
  // Rank 0 tells the workers to stop; then MPI_Finalize. If a worker was lost, or rank 0 left
  // a batch with tasks still out (an error mid-batch), the workers may never answer: then
  // MPI_Abort(1) instead, which does not wait for them.
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  bool active() const { return active_; }
  int rank() const { return rank_; }
  int size() const { return size_; }

  // Workers (rank > 0): run tasks until rank 0 says stop.
  void ServeTasks();
  // Rank 0 with workers: a TaskRunner that spreads tasks over them; nullptr otherwise. It must
  // not outlive this session.
  std::unique_ptr<TaskRunner> MakeTaskRunner(const MpiOptions& options = {});
  // Ends this process and every rank with `status` (MPI_Abort under MPI), after flushing
  // stdout and stderr; for when a worker is lost. Without MPI, just exits.
  [[noreturn]] void AbortJob(int status);

  static bool CompiledWithMpi();

 private:
  bool active_ = false;
  int rank_ = 0;
  int size_ = 1;
  bool must_abort_ = false;  // set by the task runner: finalizing could wait forever
};

}  // namespace interlock
