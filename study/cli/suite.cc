#include "study/cli/suite.h"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "study/cli/commands.h"
#include "study/config/config_error.h"
#include "study/config/config_file.h"

namespace interlock::cli {

bool LoadSuiteOrExit(const std::string& path, SuiteSpec& suite) {
  nlohmann::json doc;
  try {
    doc = LoadConfigFile(path).document;
  } catch (const ConfigError&) {
    return false;  // the study loader reports it
  }
  if (!doc.is_object() || doc.value("kind", nlohmann::json()) != "suite") return false;
  std::vector<ConfigIssue> issues;
  for (const auto& [key, value] : doc.items()) {
    if (key != "name" && key != "kind" && key != "description" && key != "studies" &&
        key != "$schema") {
      issues.push_back({"/" + key, value.dump(),
                        "unknown key in a suite (allowed: name, kind, description, studies)"});
    }
  }
  const auto name = doc.find("name");
  if (name == doc.end() || !name->is_string() || name->get<std::string>().empty()) {
    issues.push_back({"/name", name == doc.end() ? "" : name->dump(),
                      "required: a non-empty string"});
  } else {
    suite.name = name->get<std::string>();
  }
  suite.description = doc.value("description", "");
  const auto studies = doc.find("studies");
  const std::filesystem::path folder = std::filesystem::path(path).parent_path();
  if (studies == doc.end() || !studies->is_array() || studies->empty()) {
    issues.push_back({"/studies", studies == doc.end() ? "" : studies->dump(),
                      "required: a non-empty array of study config paths"});
  } else {
    for (std::size_t k = 0; k < studies->size(); ++k) {
      const nlohmann::json& s = (*studies)[k];
      const std::string pointer = fmt::format("/studies/{}", k);
      if (!s.is_string()) {
        issues.push_back({pointer, s.dump(), "must be a path (string)"});
        continue;
      }
      const std::filesystem::path member = folder / s.get<std::string>();
      if (!std::filesystem::is_regular_file(member)) {
        issues.push_back({pointer, s.dump(), "no such file (" + member.string() + ")"});
        continue;
      }
      suite.studies.push_back(member.string());
    }
  }
  if (!issues.empty()) {
    fmt::print(stderr, "{}\n", ConfigError(path, issues).what());
    throw ExitCode{kExitBadInput};
  }
  return true;
}

std::string SuiteTable(const SuiteSpec& suite, const std::vector<StudyRow>& rows) {
  std::string md = fmt::format("# {}\n\n", suite.name);
  if (!suite.description.empty()) md += suite.description + "\n\n";
  md += "| study | product | metric | target | achieved | relative error | parameters found | "
        "evaluations | wall time [s] |\n|---|---|---|---|---|---|---|---|---|\n";
  for (const StudyRow& r : rows) {
    const nlohmann::json& p = r.spec.test.parameters;
    const std::string product =
        p.is_object() && p.contains("product") && p["product"].is_string()
            ? p["product"].get<std::string>()
            : "-";
    std::string found;
    for (std::size_t i = 0; i < r.outcome.best_point.size(); ++i) {
      found += fmt::format("{}{} = {:.6g}", i ? ", " : "", r.spec.design.variables[i].name,
                           r.outcome.best_point[i]);
    }
    const bool calibrate = r.spec.kind == StudyKind::kCalibrate;
    const std::string metric = r.outcome.metric.empty() ? std::string("-") : r.outcome.metric;
    std::string target = "-", error = "-";
    if (calibrate) {
      target = fmt::format("{:.6g}", r.spec.calibrate.target);
      error = fmt::format("{:.2e}", std::abs(r.outcome.best_value - r.spec.calibrate.target) /
                                        std::abs(r.spec.calibrate.target));
    }
    md += fmt::format("| {} | {} | {} | {} | {:.6g} | {} | {} | {} | {:.2f} |\n", r.spec.name,
                      product, metric, target, r.outcome.best_value, error,
                      found.empty() ? "-" : found, r.outcome.evaluations,
                      r.outcome.wall_seconds);
  }
  return md;
}

void WriteTextFile(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::trunc);
  out << text;
  if (!out) {
    fmt::print(stderr, "error: cannot write {}\n", path);
    throw ExitCode{kExitRunFailed};
  }
}

}  // namespace interlock::cli
