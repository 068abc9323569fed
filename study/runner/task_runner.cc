#include "study/runner/task_runner.h"

#include "engine/error.h"
#include "study/protocols/registry.h"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <thread>

namespace interlock {

TestOutcome RunTask(const ReplicateTask& task) {
  const auto start = std::chrono::steady_clock::now();
  TestOutcome outcome;
  const std::unique_ptr<VirtualTest> test = MakeVirtualTest(task.test);
  if (!test) {
    outcome.status = EvaluationStatus::kFailed;
    outcome.message = "unknown virtual test '" + task.test + "'";
  } else {
    try {
      outcome = test->Run(task.parameters, task.seed);
    } catch (const InputError& e) {
      // The engine refused the scene the test built from checked parameters.
      outcome = TestOutcome{};
      outcome.status = EvaluationStatus::kFailed;
      outcome.message = kBadInputPrefix + std::string(e.what());
    } catch (const std::exception& e) {
      // One run's failure is recorded and the study goes on (DESIGN.md, study/).
      outcome = TestOutcome{};
      outcome.status = EvaluationStatus::kFailed;
      outcome.message = std::string("the test threw: ") + e.what();
    }
  }
  // A figure that is not a number is not a result, whichever test reported it: the replicate
  // fails with the metrics named, and they are dropped from the outcome (their value is in the
  // message), so that no mean, best or search sees them and the outcome's exact text form
  // (ToJson, between MPI ranks) stays numbers. Here, where every run of every test passes,
  // locally and on MPI ranks alike.
  std::string not_finite;
  for (auto it = outcome.metrics.begin(); it != outcome.metrics.end();) {
    if (std::isfinite(it->second)) {
      ++it;
      continue;
    }
    not_finite += fmt::format("{}metric '{}' is {}", not_finite.empty() ? "" : ", ", it->first,
                              std::isnan(it->second) ? "nan" : (it->second > 0 ? "inf" : "-inf"));
    it = outcome.metrics.erase(it);
  }
  if (!not_finite.empty()) {
    if (outcome.status == EvaluationStatus::kOk) {
      outcome.status = EvaluationStatus::kFailed;
      outcome.message = not_finite + (outcome.message.empty() ? "" : "; " + outcome.message);
    } else {
      outcome.message += (outcome.message.empty() ? "" : "; ") + not_finite;
    }
  }
  outcome.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return outcome;
}

std::vector<TestOutcome> LocalTaskRunner::Run(const std::vector<ReplicateTask>& tasks,
                                               const OutcomeCallback& on_done) {
  std::vector<TestOutcome> out(tasks.size());
  const std::size_t workers = std::min<std::size_t>(static_cast<std::size_t>(jobs_), tasks.size());
  if (workers <= 1) {
    for (std::size_t k = 0; k < tasks.size(); ++k) {
      out[k] = RunTask(tasks[k]);
      if (on_done) on_done(k, out[k]);
    }
    return out;
  }
  // Each worker takes the next task not yet taken; outcomes land in their task's slot, so the
  // result does not depend on which worker ran what (each run is deterministic on its own).
  // Finished task indices are queued for this thread, which alone calls `on_done`.
  std::atomic<std::size_t> next{0};
  std::mutex mutex;
  std::condition_variable finished_cv;
  std::deque<std::size_t> finished;
  std::vector<std::thread> pool;
  for (std::size_t w = 0; w < workers; ++w) {
    pool.emplace_back([&] {
      for (std::size_t k = next++; k < tasks.size(); k = next++) {
        TestOutcome outcome = RunTask(tasks[k]);
        std::lock_guard<std::mutex> lock(mutex);
        out[k] = std::move(outcome);
        finished.push_back(k);
        finished_cv.notify_one();
      }
    });
  }
  for (std::size_t reported = 0; reported < tasks.size(); ++reported) {
    std::size_t k;
    {
      std::unique_lock<std::mutex> lock(mutex);
      finished_cv.wait(lock, [&] { return !finished.empty(); });
      k = finished.front();
      finished.pop_front();
    }
    // out[k] is complete and no worker touches it again.
    if (on_done) on_done(k, out[k]);
  }
  for (std::thread& t : pool) t.join();
  return out;
}

nlohmann::json ToJson(const ReplicateTask& task) {
  return {{"test", task.test}, {"parameters", task.parameters}, {"seed", task.seed}};
}

ReplicateTask TaskFromJson(const nlohmann::json& j) {
  return {j.at("test").get<std::string>(), j.at("parameters"), j.at("seed").get<std::uint64_t>()};
}

nlohmann::json ToJson(const TestOutcome& o) {
  nlohmann::json series = nlohmann::json::array();
  for (const TimeSeries& s : o.series) {
    series.push_back({{"name", s.name}, {"x_label", s.x_label}, {"y_label", s.y_label},
                      {"x", s.x}, {"y", s.y}});
  }
  return {{"status", static_cast<int>(o.status)}, {"message", o.message}, {"metrics", o.metrics},
          {"series", series}, {"wall_seconds", o.wall_seconds}};
}

TestOutcome OutcomeFromJson(const nlohmann::json& j) {
  TestOutcome o;
  o.status = static_cast<EvaluationStatus>(j.at("status").get<int>());
  o.message = j.at("message").get<std::string>();
  o.metrics = j.at("metrics").get<std::map<std::string, double>>();
  for (const auto& s : j.at("series")) {
    o.series.push_back({s.at("name").get<std::string>(), s.at("x_label").get<std::string>(),
                        s.at("y_label").get<std::string>(), s.at("x").get<std::vector<double>>(),
                        s.at("y").get<std::vector<double>>()});
  }
  o.wall_seconds = j.at("wall_seconds").get<double>();
  return o;
}

}  // namespace interlock
