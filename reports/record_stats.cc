#include "reports/record_stats.h"

#include <fmt/format.h>

#include <memory>

#include <set>
#include <vector>

#include "study/protocols/registry.h"  // the test's metric units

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

std::vector<std::string> MetricNames(const ResultStore& store) {
  std::set<std::string> names;
  for (const EvaluationRecord& e : store.evaluations()) {
    for (const ReplicateResult& r : e.replicates) {
      for (const auto& [name, value] : r.metrics) names.insert(name);
    }
  }
  return {names.begin(), names.end()};
}

std::string MetricColumn(const std::string& metric, const std::string& unit) {
  if (unit.empty() || unit == "1") return metric;
  std::string suffix;
  for (std::size_t i = 0; i < unit.size(); ++i) {
    if (unit[i] == '/') {
      suffix += "_per_";
    } else if (unit.compare(i, 2, "\xc2\xb7") == 0 || unit[i] == ' ' || unit[i] == '*') {
      if (unit[i] != ' ' && unit[i] != '*') ++i;  // the middle dot is two bytes of UTF-8
      suffix += '_';
    } else if (unit[i] != '^') {
      suffix += unit[i];
    }
  }
  return metric + "_" + suffix;
}

std::string UniqueColumn(const std::string& name, const std::string& kind,
                         std::set<std::string>& used) {
  std::string column = name;
  if (used.count(column)) column += "_" + kind;
  while (used.count(column)) column += "_";
  used.insert(column);
  return column;
}

ShownUnit ShownUnitOf(const std::string& si_unit) {
  if (si_unit == "m") return {"mm", 1e3};
  if (si_unit == "m/cycle") return {"mm/cycle", 1e3};
  if (si_unit == "Pa") return {"kPa", 1e-3};
  if (si_unit == "1") return {"", 1.0};
  return {si_unit, 1.0};
}

std::string MetricUnit(const StudySpec& spec, const std::string& metric) {
  const std::unique_ptr<VirtualTest> test = MakeVirtualTest(spec.test.name);
  if (!test) return "";
  for (const MetricInfo& info : test->MetricInfos()) {
    if (info.name == metric) return info.unit;
  }
  return "";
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

namespace {

// The value at `pointer` in `document`, or null.
nlohmann::json At(const nlohmann::json& document, const std::string& pointer) {
  try {
    const nlohmann::json::json_pointer where(pointer);
    return document.contains(where) ? document.at(where) : nlohmann::json();
  } catch (const nlohmann::json::exception&) {
    return nlohmann::json();
  }
}

// What a record written before the options were kept can say: the study's own values.
nlohmann::json GivenOption(const StudySpec& spec, const EvaluationRecord& e,
                           const std::string& pointer) {
  for (std::size_t i = 0; i < spec.design.variables.size() && i < e.point.size(); ++i) {
    const VariableSpec& v = spec.design.variables[i];
    const std::string path = v.path.empty() ? "/test/parameters/" + v.name : v.path;
    if (path != "/test/parameters" + pointer) continue;
    if (v.kind == VariableKind::kCategorical) {
      const auto k = static_cast<std::size_t>(std::llround(e.point[i]));
      return k < v.choices.size() ? v.choices[k] : nlohmann::json();
    }
    return e.point[i];
  }
  return At(spec.test.parameters, pointer);
}

}  // namespace

nlohmann::json Option(const StudySpec& spec, const EvaluationRecord& e,
                      const std::string& pointer) {
  if (e.resolved_parameters.empty()) return GivenOption(spec, e, pointer);
  try {
    return At(nlohmann::json::parse(e.resolved_parameters), pointer);
  } catch (const nlohmann::json::exception&) {
    return GivenOption(spec, e, pointer);
  }
}

double Number(const StudySpec& spec, const EvaluationRecord& e, const std::string& pointer) {
  const nlohmann::json value = Option(spec, e, pointer);
  return value.is_number() ? value.get<double>() : std::nan("");
}

std::string Text(const StudySpec& spec, const EvaluationRecord& e, const std::string& pointer) {
  const nlohmann::json value = Option(spec, e, pointer);
  return value.is_string() ? value.get<std::string>() : "";
}

std::string Product(const ResultStore& store, const StudySpec& spec) {
  for (const EvaluationRecord& e : store.evaluations()) {
    if (std::string product = Text(spec, e, "/geogrid/product"); !product.empty()) return product;
  }
  // No evaluation yet (or none that says): what the study gave.
  const nlohmann::json given = At(spec.test.parameters, "/geogrid/product");
  return given.is_string() ? given.get<std::string>() : "";
}

const TimeSeries* FindSeries(const ReplicateResult& r, const std::string& name) {
  for (const TimeSeries& s : r.series) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

}  // namespace interlock::report_stats
