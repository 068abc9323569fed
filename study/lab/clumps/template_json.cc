#include "study/lab/clumps/template_json.h"

#include <set>

#include "engine/error.h"
#include "study/text/closest_name.h"
#include "study/text/json_text.h"

namespace interlock::clumps {
namespace {

using nlohmann::json;

std::string Member(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}
std::string Element(const std::string& path, std::size_t index) {
  return path + "[" + std::to_string(index) + "]";
}
std::string Where(const std::string& path) { return path.empty() ? "(document)" : path; }

[[noreturn]] void Fail(const std::string& path, const json& value, const std::string& rule) {
  throw InputError(Where(path), CompactJson(value), rule);
}

void RequireObject(const json& value, const std::string& path,
                   const std::vector<std::string>& keys) {
  if (!value.is_object()) Fail(path, value, "must be an object");
  for (const auto& [key, member] : value.items()) {
    bool known = false;
    for (const std::string& k : keys) known = known || key == k;
    if (known) continue;
    const std::string closest = ClosestName(key, keys);
    std::string allowed;
    for (const std::string& k : keys) allowed += (allowed.empty() ? "'" : ", '") + k + "'";
    Fail(Member(path, key), member,
         "unknown key" + (closest.empty() ? "" : " (did you mean '" + closest + "'?)") +
             "; allowed: " + allowed);
  }
  for (const std::string& k : keys) {
    if (!value.contains(k)) throw InputError(Member(path, k), "(missing)", "is required");
  }
}

double Number(const json& value, const std::string& path) {
  // JSON has no NaN or infinity, so any number is finite.
  if (!value.is_number()) Fail(path, value, "must be a number");
  return value.get<double>();
}

Pebble ParsePebble(const json& value, const std::string& path) {
  RequireObject(value, path, {"position", "radius"});
  const json& position = value["position"];
  const std::string position_path = Member(path, "position");
  if (!position.is_array() || position.size() != 3) {
    Fail(position_path, position, "must be an array of three numbers [x, y, z] (m)");
  }
  Pebble p;
  for (std::size_t a = 0; a < 3; ++a) {
    p.position[static_cast<int>(a)] = Number(position[a], Element(position_path, a));
  }
  p.radius = Number(value["radius"], Member(path, "radius"));
  return p;
}

}  // namespace

ClumpTemplate ParseClumpTemplate(const json& object, const std::string& path) {
  RequireObject(object, path, {"name", "pebbles"});
  const json& name = object["name"];
  if (!name.is_string() || name.get<std::string>().empty()) {
    Fail(Member(path, "name"), name, "must be a non-empty string");
  }
  const json& pebbles = object["pebbles"];
  const std::string pebbles_path = Member(path, "pebbles");
  if (!pebbles.is_array()) Fail(pebbles_path, pebbles, "must be an array of pebbles");
  ClumpTemplate t;
  t.name = name.get<std::string>();
  for (std::size_t i = 0; i < pebbles.size(); ++i) {
    t.pebbles.push_back(ParsePebble(pebbles[i], Element(pebbles_path, i)));
  }
  // The geometric rules, worded with the JSON path of the value that breaks them.
  if (const auto problem = t.FindProblem()) {
    std::string where = pebbles_path;
    if (problem->pebble) {
      where = Element(pebbles_path, *problem->pebble);
      if (!problem->field.empty()) where = Member(where, problem->field);
    }
    const std::string value =
        problem->pebble && !problem->field.empty()
            ? CompactJson(pebbles[*problem->pebble][problem->field])
            : (problem->pebble ? CompactJson(pebbles[*problem->pebble]) : CompactJson(pebbles));
    throw InputError(where, value, problem->rule);
  }
  return t;
}

std::vector<ClumpTemplate> ParseClumpTemplates(const json& document) {
  if (document.is_object() && document.contains("templates")) {
    RequireObject(document, "", {"templates"});
    const json& list = document["templates"];
    if (!list.is_array() || list.empty()) {
      Fail("templates", list, "must be a non-empty array of templates");
    }
    std::vector<ClumpTemplate> templates;
    std::set<std::string> names;
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string path = Element("templates", i);
      templates.push_back(ParseClumpTemplate(list[i], path));
      if (!names.insert(templates.back().name).second) {
        Fail(Member(path, "name"), list[i]["name"], "repeats the name of an earlier template");
      }
    }
    return templates;
  }
  return {ParseClumpTemplate(document, "")};
}

}  // namespace interlock::clumps
