#include "study/config/calibration_targets.h"

#include <cmath>
#include <map>

#include "study/text/json_text.h"

namespace interlock {

using nlohmann::json;

json TargetBaseParameters(const CalibrationTargetSpec& target, const TestSpec& study_test) {
  json parameters = target.test == study_test.name ? study_test.parameters : json::object();
  if (!parameters.is_object()) parameters = json::object();
  parameters.merge_patch(target.parameters);
  return parameters;
}

std::vector<CalibrationTargetSpec> ParseCalibrationTargets(const json& targets,
                                                           const TestSpec& study_test,
                                                           std::vector<ConfigIssue>& issues) {
  std::vector<CalibrationTargetSpec> out;
  std::map<std::string, std::size_t> names;
  std::map<std::string, std::size_t> definitions;
  for (std::size_t k = 0; k < targets.size(); ++k) {
    const json& t = targets[k];
    const std::string at = ChildPointer("/calibrate/targets", k);
    CalibrationTargetSpec target;
    target.test = t.value("test", study_test.name);
    target.metric = t.at("metric").get<std::string>();
    target.value = t.at("value").get<double>();
    if (t.contains("parameters")) target.parameters = t.at("parameters");
    if (t.contains("uncertainty")) {
      target.uncertainty = t.at("uncertainty").get<double>();
      if (!(target.uncertainty > 0.0)) {
        issues.push_back({at + "/uncertainty", CompactJson(t.at("uncertainty")),
                          "must be > 0: a standard deviation, the weight 1/uncertainty^2 of the "
                          "target's residual"});
      }
    } else {
      const double rel = t.at("uncertainty_rel").get<double>();
      target.uncertainty = rel * std::abs(target.value);
      if (!(rel > 0.0)) {
        issues.push_back({at + "/uncertainty_rel", CompactJson(t.at("uncertainty_rel")),
                          "must be > 0: a standard deviation as a fraction of |value|"});
      } else if (!(target.uncertainty > 0.0)) {
        issues.push_back({at + "/uncertainty_rel", CompactJson(t.at("uncertainty_rel")),
                          "is relative to value, which is 0: give an absolute uncertainty"});
      }
    }
    const std::string definition =
        json({target.test, TargetBaseParameters(target, study_test), target.metric}).dump();
    if (const auto [it, fresh] = definitions.emplace(definition, k); !fresh) {
      issues.push_back({at, CompactJson(t),
                        "the same measurement (test, parameters and metric) as "
                        "/calibrate/targets/" + std::to_string(it->second) +
                        ": give one target, with the uncertainty of the combined measurements"});
    }
    std::string name = t.value("name", target.test + "/" + target.metric);
    if (!t.contains("name") && names.count(name) > 0) name += "#" + std::to_string(k);
    if (const auto [it, fresh] = names.emplace(name, k); !fresh) {
      issues.push_back({at + "/name", CompactJson(name),
                        "two targets share this name (also /calibrate/targets/" +
                            std::to_string(it->second) + ")"});
    }
    target.name = name;
    out.push_back(std::move(target));
  }
  return out;
}

}  // namespace interlock
