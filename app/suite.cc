#include "app/suite.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

#include "app/commands.h"
#include "study/config/config_error.h"
#include "study/config/config_file.h"
#include "study/text/json_text.h"

namespace interlock::cli {

namespace {

// The study rule for names (configs/schema/study.schema.json "name"): a suite's name is a
// folder under results/ too, so it must not hold a separator, "." or ".." or a control byte.
bool IsIdentifier(const std::string& name) {
  if (name.empty() || name.size() > 100) return false;
  const auto ok = [](char c) {
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
           c == '.' || c == '_' || c == '+' || c == '-';
  };
  const char first = name.front();
  if (first == '.' || first == '_' || first == '+' || first == '-') return false;
  return std::all_of(name.begin(), name.end(), ok);
}

// A member's name and whether it is a suite itself, read from its document ("" and false when
// it cannot be read: the member's own check reports that).
struct MemberHead {
  std::string name;
  bool is_suite = false;
};

MemberHead ReadMemberHead(const std::filesystem::path& member) {
  MemberHead head;
  try {
    const nlohmann::json doc = LoadConfigFile(member.string()).document;
    if (!doc.is_object()) return head;
    const auto kind = doc.find("kind");
    head.is_suite = kind != doc.end() && *kind == "suite";
    const auto name = doc.find("name");
    if (name != doc.end() && name->is_string()) head.name = name->get<std::string>();
  } catch (const ConfigError&) {
  }
  return head;
}

}  // namespace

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
      issues.push_back({ChildPointer("", key), CompactJson(value),
                        "unknown key in a suite (allowed: name, kind, description, studies)"});
    }
  }
  const auto name = doc.find("name");
  if (name == doc.end() || !name->is_string() || !IsIdentifier(name->get<std::string>())) {
    issues.push_back({"/name", name == doc.end() ? "" : CompactJson(*name),
                      "required: a name of letters, digits and . _ + - (not first), at most 100 "
                      "characters (it names the folder results/<name>)"});
  } else {
    suite.name = name->get<std::string>();
  }
  if (const auto description = doc.find("description"); description != doc.end()) {
    if (description->is_string()) {
      suite.description = description->get<std::string>();
    } else {
      issues.push_back({"/description", CompactJson(*description), "must be a string"});
    }
  }
  const auto studies = doc.find("studies");
  const std::filesystem::path folder = std::filesystem::path(path).parent_path();
  if (studies == doc.end() || !studies->is_array() || studies->empty()) {
    issues.push_back({"/studies", studies == doc.end() ? "" : CompactJson(*studies),
                      "required: a non-empty array of study config paths"});
  } else {
    // Each member runs into OUT/<its name>/: two members of one name (or one file listed twice)
    // would share a store, and a suite inside a suite (or listing itself) would recurse.
    std::map<std::string, std::string> pointer_of_file;
    std::map<std::string, std::string> pointer_of_name;
    for (std::size_t k = 0; k < studies->size(); ++k) {
      const nlohmann::json& s = (*studies)[k];
      const std::string pointer = fmt::format("/studies/{}", k);
      if (!s.is_string()) {
        issues.push_back({pointer, CompactJson(s), "must be a path (string)"});
        continue;
      }
      const std::filesystem::path member = folder / s.get<std::string>();
      std::error_code error;
      const bool is_file = std::filesystem::is_regular_file(member, error);
      if (error || !is_file) {
        issues.push_back({pointer, CompactJson(s),
                          "no such file (" + CutText(member.string(), 120) +
                              (error ? ": " + error.message() : std::string()) + ")"});
        continue;
      }
      const std::string canonical = std::filesystem::weakly_canonical(member, error).string();
      const std::string file_key = error ? member.lexically_normal().string() : canonical;
      if (const auto [it, fresh] = pointer_of_file.emplace(file_key, pointer); !fresh) {
        issues.push_back({pointer, CompactJson(s), "the same file as " + it->second});
        continue;
      }
      const MemberHead head = ReadMemberHead(member);
      if (head.is_suite) {
        issues.push_back({pointer, CompactJson(s),
                          "is a suite; a suite's members must be studies (suites do not nest)"});
        continue;
      }
      if (!head.name.empty()) {
        if (const auto [it, fresh] = pointer_of_name.emplace(head.name, pointer); !fresh) {
          issues.push_back({pointer, CompactJson(s),
                            "a study named '" + CutText(head.name, 60) + "', as is " +
                                it->second + "; each member runs into OUT/<its name>/, so "
                                             "names must differ"});
          continue;
        }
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
