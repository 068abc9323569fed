#include "reports/record_stats.h"

#include <fmt/format.h>

#include <vector>

namespace interlock::report_stats {

Stat Of(const EvaluationRecord& e, const std::string& metric) {
  std::vector<double> v;
  for (const ReplicateResult& r : e.replicates) {
    if (r.status != EvaluationStatus::kOk) continue;
    const auto it = r.metrics.find(metric);
    if (it != r.metrics.end() && std::isfinite(it->second)) v.push_back(it->second);
  }
  Stat s;
  s.n = static_cast<int>(v.size());
  if (v.empty()) return s;
  double sum = 0.0;
  for (double x : v) sum += x;
  s.mean = sum / s.n;
  double ss = 0.0;
  for (double x : v) ss += (x - s.mean) * (x - s.mean);
  s.std_error = s.n > 1 ? std::sqrt(ss / (s.n - 1)) / std::sqrt(static_cast<double>(s.n)) : 0.0;
  return s;
}

std::string Mm(const Stat& s) {
  if (!std::isfinite(s.mean)) return "-";
  if (s.n > 1) return fmt::format("{:.1f} ± {:.1f}", 1e3 * s.mean, 1e3 * s.std_error);
  return fmt::format("{:.1f}", 1e3 * s.mean);
}

std::string Percent(const Stat& s) {
  if (!std::isfinite(s.mean)) return "-";
  if (s.n > 1) return fmt::format("{:.0f} ± {:.0f}", 100 * s.mean, 100 * s.std_error);
  return fmt::format("{:.0f}", 100 * s.mean);
}

// The value of test parameter `name` at this evaluation: a design variable's, else the config's.
double Parameter(const StudySpec& spec, const EvaluationRecord& e, const std::string& name,
                 double fallback) {
  for (std::size_t i = 0; i < spec.design.variables.size() && i < e.point.size(); ++i) {
    const VariableSpec& v = spec.design.variables[i];
    const std::string path = v.path.empty() ? "/test/parameters/" + v.name : v.path;
    if (path != "/test/parameters/" + name) continue;
    if (i < e.labels.size() && !e.labels[i].empty()) {
      try {
        return std::stod(e.labels[i]);
      } catch (const std::exception&) {
        return fallback;
      }
    }
    return e.point[i];
  }
  const nlohmann::json& p = spec.test.parameters;
  return p.contains(name) && p.at(name).is_number() ? p.at(name).get<double>() : fallback;
}

std::string Product(const StudySpec& spec) {
  const nlohmann::json& p = spec.test.parameters;
  if (p.contains("geogrid") && p.at("geogrid").contains("product")) {
    return p.at("geogrid").at("product").get<std::string>();
  }
  return "TX190L";
}

const TimeSeries* FindSeries(const ReplicateResult& r, const std::string& name) {
  for (const TimeSeries& s : r.series) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

}  // namespace interlock::report_stats
