#include "study/runner/mpi_session.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <future>
#include <string>
#include <thread>
#include <vector>

#ifdef INTERLOCK_HAVE_MPI
#include <mpi.h>
#endif

namespace interlock {
namespace {

bool LaunchedByMpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "MPI_LOCALNRANKS"}) {
    if (std::getenv(v) != nullptr) return true;
  }
  return false;
}

#ifdef INTERLOCK_HAVE_MPI
constexpr int kTagTask = 1;
constexpr int kTagResult = 2;
constexpr int kTagStop = 3;
constexpr int kTagHeartbeat = 4;  // empty: "still running my task"

using Clock = std::chrono::steady_clock;

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

void SendText(const std::string& text, int to, int tag) {
  MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, to, tag, MPI_COMM_WORLD);
}

// MPI_Probe, but sleeping between polls: OpenMPI's blocking calls spin, so a rank 0 waiting for
// results (or a worker waiting for a task) would otherwise keep a core busy — on a machine with
// as many cores as workers, a third of the CPU for -np 3 on 2 cores. A task takes seconds or
// hours, so a millisecond of latency costs nothing.
void PoliteProbe(int from, int tag, MPI_Status& status) {
  int flag = 0;
  while (true) {
    MPI_Iprobe(from, tag, MPI_COMM_WORLD, &flag, &status);
    if (flag) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

// The message `status` describes (probed, not yet received).
std::string ReceiveProbed(const MPI_Status& status) {
  MPI_Status probed = status;
  int count = 0;
  MPI_Get_count(&probed, MPI_CHAR, &count);
  std::string text(static_cast<std::size_t>(count), '\0');
  MPI_Recv(text.data(), count, MPI_CHAR, probed.MPI_SOURCE, probed.MPI_TAG, MPI_COMM_WORLD,
           MPI_STATUS_IGNORE);
  return text;
}

std::string ReceiveText(int from, int tag, MPI_Status& status) {
  PoliteProbe(from, tag, status);
  return ReceiveProbed(status);
}

constexpr const char* kResumeAdvice =
    "the study stopped; what finished is stored; resume with --resume (serial or under mpirun)";

class MpiTaskRunner : public TaskRunner {
 public:
  MpiTaskRunner(int size, const MpiOptions& options, bool* must_abort)
      : size_(size), options_(options), must_abort_(must_abort) {}
  int workers() const override { return size_ - 1; }

  std::vector<TestOutcome> Run(const std::vector<ReplicateTask>& tasks,
                               const OutcomeCallback& on_done) override {
    std::vector<TestOutcome> outcomes(tasks.size());
    std::size_t next = 0, done = 0;
    std::vector<Busy> busy(static_cast<std::size_t>(size_));  // per worker
    // Tasks are out until the last result is in: leaving before (a lost worker, an error while
    // storing) means the workers may never be heard again, and the session must not wait.
    struct OutstandingGuard {
      bool* must_abort;
      bool armed = true;
      ~OutstandingGuard() {
        if (armed) *must_abort = true;
      }
    } guard{must_abort_};
    auto send = [&](int worker) {
      nlohmann::json message = ToJson(tasks[next]);
      message["id"] = next;
      message["heartbeat_s"] = HeartbeatInterval();
      SendText(message.dump(), worker, kTagTask);
      const Clock::time_point now = Clock::now();
      busy[static_cast<std::size_t>(worker)] = {static_cast<long>(next), now, now};
      ++next;
    };
    for (int w = 1; w < size_ && next < tasks.size(); ++w) send(w);
    while (done < tasks.size()) {
      int flag = 0;
      MPI_Status status;
      MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
      if (!flag) {
        // Every message that came is handled, so a silence now is the worker's: time rank 0
        // spent elsewhere (storing) is not counted against it, its heartbeats wait in the queue.
        CheckWorkers(busy, tasks);
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
        continue;
      }
      const std::string text = ReceiveProbed(status);
      Busy& worker = busy.at(static_cast<std::size_t>(status.MPI_SOURCE));
      worker.heard = Clock::now();
      if (status.MPI_TAG != kTagResult) continue;  // a heartbeat
      const nlohmann::json message = nlohmann::json::parse(text);
      const std::size_t id = message.at("id").get<std::size_t>();
      outcomes.at(id) = OutcomeFromJson(message.at("outcome"));
      worker.task = -1;
      ++done;
      if (on_done) on_done(id, outcomes[id]);
      if (next < tasks.size()) send(status.MPI_SOURCE);
    }
    guard.armed = false;
    return outcomes;
  }

 private:
  struct Busy {
    long task = -1;  // index of the task the worker runs; -1: idle
    Clock::time_point sent;   // when it was sent
    Clock::time_point heard;  // the worker's last message (or the send)
  };

  double HeartbeatInterval() const {
    const double quarter = options_.worker_timeout_s / 4.0;
    return options_.worker_timeout_s > 0.0 ? std::min(options_.heartbeat_interval_s, quarter)
                                           : options_.heartbeat_interval_s;
  }

  // Throws WorkerLostError for the first busy worker silent past the timeout or running past
  // the deadline.
  void CheckWorkers(const std::vector<Busy>& busy, const std::vector<ReplicateTask>& tasks) const {
    const Clock::time_point now = Clock::now();
    for (std::size_t w = 1; w < busy.size(); ++w) {
      if (busy[w].task < 0) continue;
      const ReplicateTask& task = tasks.at(static_cast<std::size_t>(busy[w].task));
      const double silent = Seconds(now - busy[w].heard);
      const double running = Seconds(now - busy[w].sent);
      if (options_.worker_timeout_s > 0.0 && silent > options_.worker_timeout_s) {
        throw WorkerLostError(fmt::format(
            "rank {} has sent nothing for {:.1f} s (--worker-timeout {:g} s) while running test "
            "'{}' seed {} (task {} of {} in this batch, sent {:.1f} s ago): it is stopped or "
            "hung; {}",
            w, silent, options_.worker_timeout_s, task.test, task.seed, busy[w].task + 1,
            tasks.size(), running, kResumeAdvice));
      }
      if (options_.task_deadline_s > 0.0 && running > options_.task_deadline_s) {
        throw WorkerLostError(fmt::format(
            "rank {} has run test '{}' seed {} (task {} of {} in this batch) for {:.1f} s, past "
            "--task-deadline {:g} s (last heard from {:.1f} s ago): the run is stuck or slower "
            "than the deadline allows; {}, with a longer --task-deadline if it is merely slow",
            w, task.test, task.seed, busy[w].task + 1, tasks.size(), running,
            options_.task_deadline_s, silent, kResumeAdvice));
      }
    }
  }

  int size_;
  MpiOptions options_;
  bool* must_abort_;  // the session's: set while tasks are out and Run() leaves
};
#endif

}  // namespace

bool MpiSession::CompiledWithMpi() {
#ifdef INTERLOCK_HAVE_MPI
  return true;
#else
  return false;
#endif
}

MpiSession::MpiSession(int& argc, char**& argv) {
#ifdef INTERLOCK_HAVE_MPI
  if (!LaunchedByMpi()) return;
  // The task runs on a thread of its own while the main thread alone calls MPI (heartbeats).
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  active_ = true;
#else
  (void)argc;
  (void)argv;
  (void)LaunchedByMpi;
#endif
}

MpiSession::~MpiSession() {
#ifdef INTERLOCK_HAVE_MPI
  if (!active_) return;
  // A stopped or hung worker would never reach MPI_Finalize, nor receive its stop.
  if (must_abort_) AbortJob(1);
  if (rank_ == 0) {
    for (int w = 1; w < size_; ++w) SendText("", w, kTagStop);
  }
  MPI_Finalize();
#endif
}

void MpiSession::ServeTasks() {
#ifdef INTERLOCK_HAVE_MPI
  while (true) {
    MPI_Status status;
    PoliteProbe(0, MPI_ANY_TAG, status);
    if (status.MPI_TAG == kTagStop) {
      ReceiveText(0, kTagStop, status);
      return;
    }
    const nlohmann::json message = nlohmann::json::parse(ReceiveText(0, kTagTask, status));
    const ReplicateTask task = TaskFromJson(message);
    // The run on its own thread, which never calls MPI; this one says it is alive meanwhile.
    std::future<TestOutcome> running =
        std::async(std::launch::async, [&task] { return RunTask(task); });
    const double heartbeat_s = message.value("heartbeat_s", 0.0);
    if (heartbeat_s > 0.0) {
      const std::chrono::duration<double> interval(heartbeat_s);
      while (running.wait_for(interval) != std::future_status::ready) {
        SendText("", 0, kTagHeartbeat);
      }
    }
    const TestOutcome outcome = running.get();
    const nlohmann::json reply = {{"id", message.at("id")}, {"outcome", ToJson(outcome)}};
    SendText(reply.dump(), 0, kTagResult);
  }
#endif
}

std::unique_ptr<TaskRunner> MpiSession::MakeTaskRunner(const MpiOptions& options) {
#ifdef INTERLOCK_HAVE_MPI
  if (active_ && rank_ == 0 && size_ > 1) {
    return std::make_unique<MpiTaskRunner>(size_, options, &must_abort_);
  }
#else
  (void)options;
#endif
  return nullptr;
}

void MpiSession::AbortJob(int status) {
  std::fflush(stdout);
  std::fflush(stderr);
#ifdef INTERLOCK_HAVE_MPI
  if (active_) MPI_Abort(MPI_COMM_WORLD, status);
#endif
  std::_Exit(status);
}

}  // namespace interlock
