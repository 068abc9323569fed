#include "study/runner/progress.h"

#include <fmt/format.h>
#include <unistd.h>

#include <cmath>

namespace interlock {

std::string FormatDuration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0.0) return "--:--:--";
  const auto s = static_cast<long long>(std::llround(seconds));
  return fmt::format("{:02}:{:02}:{:02}", s / 3600, (s / 60) % 60, s % 60);
}

Progress::Progress(std::string label, std::int64_t planned, bool quiet, std::FILE* out,
                   double interval_s)
    : label_(std::move(label)),
      planned_(planned),
      quiet_(quiet),
      out_(out),
      terminal_(out != nullptr && isatty(fileno(out))),
      interval_s_(interval_s),
      start_(std::chrono::steady_clock::now()),
      last_print_(start_) {}

std::string Progress::Line(std::int64_t done, const std::string& best) const {
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double left = done > 0 && planned_ > done
                          ? elapsed / static_cast<double>(done) * static_cast<double>(planned_ - done)
                          : 0.0;
  std::string line = fmt::format("[{}] {}/{} evaluations", label_, done, planned_);
  if (!best.empty()) line += ", best " + best;
  line += ", elapsed " + FormatDuration(elapsed);
  if (planned_ > done) line += ", left ~" + FormatDuration(left);
  return line;
}

void Progress::Update(std::int64_t done, const std::string& best) {
  if (quiet_ || out_ == nullptr) return;
  const auto now = std::chrono::steady_clock::now();
  if (terminal_) {
    fmt::print(out_, "\r\033[K{}", Line(done, best));
    std::fflush(out_);
    return;
  }
  if (std::chrono::duration<double>(now - last_print_).count() < interval_s_) return;
  last_print_ = now;
  fmt::print(out_, "{}\n", Line(done, best));
  std::fflush(out_);
}

void Progress::Finish(std::int64_t done, const std::string& best) {
  if (quiet_ || out_ == nullptr) return;
  if (terminal_) fmt::print(out_, "\r\033[K");
  fmt::print(out_, "{}\n", Line(done, best));
  std::fflush(out_);
}

}  // namespace interlock
