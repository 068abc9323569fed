// Progress: the one line a long study shows — evaluations done of planned, current best,
// elapsed and estimated time left. On a terminal it rewrites itself in place; otherwise (a log
// file, CI) it prints a plain line at most every `interval_s` seconds. Quiet prints nothing.
#pragma once

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>

namespace interlock {

class Progress {
 public:
  Progress(std::string label, std::int64_t planned, bool quiet, std::FILE* out = stderr,
           double interval_s = 10.0);
  // One more evaluation finished; `best` describes the current best ("" if none yet).
  void Update(std::int64_t done, const std::string& best);
  // Final line (always printed unless quiet).
  void Finish(std::int64_t done, const std::string& best);
  void set_planned(std::int64_t planned) { planned_ = planned; }

 private:
  std::string Line(std::int64_t done, const std::string& best) const;

  std::string label_;
  std::int64_t planned_;
  bool quiet_;
  std::FILE* out_;
  bool terminal_;
  double interval_s_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_print_;
};

// "01:02:03" for a duration in seconds.
std::string FormatDuration(double seconds);

}  // namespace interlock
