#include "study/config/schema_validator.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

#include "study/text/closest_name.h"
#include "study/text/json_text.h"

namespace interlock {
namespace {

using nlohmann::json;

// Keywords whose value is ignored by validation (annotations, containers of definitions).
// "x-pattern-rule" (Interlock's own annotation) words a "pattern" for people: the rule a failed
// match reports instead of the regular expression.
const std::set<std::string> kIgnoredKeywords = {"$schema",  "$comment", "title",
                                                "description", "default", "examples",
                                                "$defs",    "definitions", "x-pattern-rule"};
// clang-format off
const std::set<std::string> kCheckedKeywords = {
    "type", "enum", "const", "minimum", "maximum", "exclusiveMinimum", "exclusiveMaximum",
    "minLength", "maxLength", "pattern", "items", "minItems", "maxItems", "properties",
    "required", "additionalProperties", "allOf", "anyOf", "oneOf", "not", "if", "then", "else",
    "$ref"};
// clang-format on
const std::set<std::string> kTypeNames = {"null",   "boolean", "object", "array",
                                          "string", "number",  "integer"};

// A $ref chain longer than this is a loop that consumes no instance ({"$ref": "#"} in itself).
constexpr int kMaxRefDepth = 64;

// A virtual test's parameters schema beside the study schema (configs/schema/tests/): for
// editors; the test checks its parameters itself (schema_validator.h).
bool IsTestParametersRef(const std::string& ref) {
  static const std::regex kTestSchema("tests/[a-z_]+\\.schema\\.json");
  return std::regex_match(ref, kTestSchema);
}

bool IsInteger(const json& value) {
  if (value.is_number_integer()) return true;  // signed and unsigned
  if (!value.is_number_float()) return false;
  const double x = value.get<double>();
  return std::isfinite(x) && std::floor(x) == x;
}

bool HasType(const json& value, const std::string& type) {
  if (type == "null") return value.is_null();
  if (type == "boolean") return value.is_boolean();
  if (type == "object") return value.is_object();
  if (type == "array") return value.is_array();
  if (type == "string") return value.is_string();
  if (type == "number") return value.is_number();
  return IsInteger(value);  // "integer"; names were checked at construction
}

// Type name as a message uses it: what was found.
std::string TypeOf(const json& value) {
  if (value.is_number_integer()) return "integer";
  if (value.is_number()) return "number";
  return value.type_name();
}

// JSON equality for enum and const: numbers compare by value (1 == 1.0), as the spec says;
// nlohmann already does so across its integer and float representations.
bool JsonEqual(const json& a, const json& b) {
  if (a.is_number() && b.is_number()) {
    if (a.is_number_float() || b.is_number_float()) return a.get<double>() == b.get<double>();
    return a == b;
  }
  if (a.type() != b.type()) return false;
  if (a.is_array()) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i) {
      if (!JsonEqual(a[i], b[i])) return false;
    }
    return true;
  }
  if (a.is_object()) {
    if (a.size() != b.size()) return false;
    for (auto it = a.begin(); it != a.end(); ++it) {
      const auto other = b.find(it.key());
      if (other == b.end() || !JsonEqual(it.value(), *other)) return false;
    }
    return true;
  }
  return a == b;
}

// Number of Unicode code points in UTF-8 text: bytes that do not continue a sequence.
std::size_t CodePoints(const std::string& text) {
  return static_cast<std::size_t>(std::count_if(text.begin(), text.end(), [](char c) {
    return (static_cast<unsigned char>(c) & 0xC0) != 0x80;
  }));
}

std::string Join(const std::vector<std::string>& items, const std::string& separator) {
  std::string text;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i > 0) text += separator;
    text += items[i];
  }
  return text;
}

std::string Plural(std::size_t n, const std::string& word) {
  return std::to_string(n) + " " + word + (n == 1 ? "" : "s");
}

// Numbers in rules as JSON writes them (shortest round trip): 0.0001, 200000, 1e-06.
std::string Number(const json& value) { return value.dump(); }

// Compares two JSON numbers exactly when both are integers (64-bit seeds, counts), else as
// doubles. Returns <0, 0, >0.
int CompareNumbers(const json& a, const json& b) {
  if (a.is_number_integer() && b.is_number_integer()) {
    const bool a_unsigned = a.is_number_unsigned();
    const bool b_unsigned = b.is_number_unsigned();
    if (a_unsigned && b_unsigned) {
      const auto x = a.get<std::uint64_t>(), y = b.get<std::uint64_t>();
      return x < y ? -1 : (x > y ? 1 : 0);
    }
    if (!a_unsigned && !b_unsigned) {
      const auto x = a.get<std::int64_t>(), y = b.get<std::int64_t>();
      return x < y ? -1 : (x > y ? 1 : 0);
    }
  }
  const double x = a.get<double>(), y = b.get<double>();
  return x < y ? -1 : (x > y ? 1 : 0);
}

std::string PercentDecode(const std::string& text) {
  std::string decoded;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '%' && i + 2 < text.size() &&
        std::isxdigit(static_cast<unsigned char>(text[i + 1])) &&
        std::isxdigit(static_cast<unsigned char>(text[i + 2]))) {
      decoded += static_cast<char>(std::stoi(text.substr(i + 1, 2), nullptr, 16));
      i += 2;
    } else {
      decoded += text[i];
    }
  }
  return decoded;
}

std::size_t PointerDepth(const std::string& pointer) {
  return static_cast<std::size_t>(std::count(pointer.begin(), pointer.end(), '/'));
}

[[noreturn]] void BadSchema(const std::string& where, const std::string& what) {
  throw std::invalid_argument("schema " + (where.empty() ? std::string("root") : where) + ": " +
                              what);
}

}  // namespace

// The whole schema is checked up front, definitions included even where nothing refers to
// them: a broken one is still a bug, and Check() can then trust every keyword's shape.
SchemaValidator::SchemaValidator(nlohmann::json schema) : schema_(std::move(schema)) {
  CheckSchema(schema_, "");
}

void SchemaValidator::CheckSchema(const json& schema, const std::string& where) {
  if (schema.is_boolean()) return;
  if (!schema.is_object()) BadSchema(where, "a schema must be an object or a boolean");
  for (auto it = schema.begin(); it != schema.end(); ++it) {
    const std::string& key = it.key();
    const json& value = it.value();
    const std::string at = ChildPointer(where, key);
    if (key == "$id" && where.empty()) continue;
    if (kIgnoredKeywords.count(key) == 0 && kCheckedKeywords.count(key) == 0) {
      BadSchema(at, "unsupported keyword '" + key + "'");
    }
    if (key == "$defs" || key == "definitions" || key == "properties") {
      if (!value.is_object()) BadSchema(at, "must be an object of schemas");
      for (auto member = value.begin(); member != value.end(); ++member) {
        CheckSchema(member.value(), ChildPointer(at, member.key()));
      }
    } else if (key == "items" || key == "additionalProperties" || key == "not" || key == "if" ||
               key == "then" || key == "else") {
      // The array form of items (tuples, draft 7) is not supported.
      if (!value.is_object() && !value.is_boolean()) BadSchema(at, "must be a schema");
      CheckSchema(value, at);
    } else if (key == "allOf" || key == "anyOf" || key == "oneOf") {
      if (!value.is_array() || value.empty()) BadSchema(at, "must be a non-empty array of schemas");
      for (std::size_t i = 0; i < value.size(); ++i) CheckSchema(value[i], ChildPointer(at, i));
    } else if (key == "type") {
      const json names = value.is_array() ? value : json::array({value});
      for (const json& name : names) {
        if (!name.is_string() || kTypeNames.count(name.get<std::string>()) == 0) {
          BadSchema(at, "unknown type " + CompactJson(name));
        }
      }
    } else if (key == "enum") {
      if (!value.is_array()) BadSchema(at, "must be an array");
    } else if (key == "required") {
      if (!value.is_array()) BadSchema(at, "must be an array of strings");
      for (const json& name : value) {
        if (!name.is_string()) BadSchema(at, "must be an array of strings");
      }
    } else if (key == "minimum" || key == "maximum" || key == "exclusiveMinimum" ||
               key == "exclusiveMaximum") {
      if (!value.is_number()) BadSchema(at, "must be a number");
    } else if (key == "minLength" || key == "maxLength" || key == "minItems" || key == "maxItems") {
      if (!IsInteger(value) || value.get<double>() < 0) {
        BadSchema(at, "must be a non-negative integer");
      }
    } else if (key == "pattern") {
      if (!value.is_string()) BadSchema(at, "must be a string");
      const std::string& pattern = value.get_ref<const std::string&>();
      try {
        patterns_.emplace(pattern, std::regex(pattern, std::regex::ECMAScript));
      } catch (const std::regex_error& error) {
        BadSchema(at, "pattern " + CompactJson(value) + " is not a valid regular expression (" +
                          error.what() + ")");
      }
    } else if (key == "$ref") {
      if (!value.is_string()) BadSchema(at, "must be a string");
      if (IsTestParametersRef(value.get<std::string>())) continue;
      try {
        Resolve(value.get<std::string>());
      } catch (const std::exception& error) {
        BadSchema(at, error.what());
      }
    }
  }
}

const json& SchemaValidator::Resolve(const std::string& ref) const {
  if (ref.empty() || ref[0] != '#') {
    throw std::invalid_argument("$ref " + ref +
                                " is not supported (only fragments of this document, '#/...')");
  }
  try {
    return schema_.at(json::json_pointer(PercentDecode(ref.substr(1))));
  } catch (const json::exception&) {
    throw std::invalid_argument("$ref " + ref + " does not resolve inside the schema");
  }
}

std::vector<ConfigIssue> SchemaValidator::Validate(const json& instance) const {
  std::vector<Found> found;
  Check(schema_, instance, "", 0, found);
  // allOf branches can repeat a rule; list each issue once, in the order found.
  std::vector<ConfigIssue> issues;
  std::set<std::pair<std::string, std::string>> seen;
  for (Found& f : found) {
    if (seen.insert({f.issue.pointer, f.issue.rule}).second) issues.push_back(std::move(f.issue));
  }
  return issues;
}

void SchemaValidator::AddIssue(std::vector<Found>& found, std::string at, const json* value,
                               std::string rule, bool discriminating) {
  Found f;
  f.issue = {std::move(at), value ? CompactJson(*value) : std::string(), std::move(rule)};
  f.discriminating = discriminating;
  f.depth = PointerDepth(f.issue.pointer);
  found.push_back(std::move(f));
}

// One instance against one schema: the keywords in a fixed order (the order of the issues),
// each group of keywords a step of its own.
void SchemaValidator::Check(const json& schema, const json& instance, const std::string& pointer,
                            int ref_depth, std::vector<Found>& found) const {
  if (schema.is_boolean()) {
    if (!schema.get<bool>()) AddIssue(found, pointer, &instance, "no value is allowed here", true);
    return;
  }

  if (const auto ref = schema.find("$ref"); ref != schema.end() &&
                                             !IsTestParametersRef(ref->get<std::string>())) {
    if (ref_depth >= kMaxRefDepth) {
      AddIssue(found, pointer, &instance, "schema $ref chain too deep (a loop in the schema)",
               false);
    } else {
      Check(Resolve(ref->get<std::string>()), instance, pointer, ref_depth + 1, found);
    }
  }

  CheckValueKeywords(schema, instance, pointer, found);
  if (instance.is_number()) CheckNumberBounds(schema, instance, pointer, found);
  if (instance.is_string()) CheckString(schema, instance, pointer, found);
  if (instance.is_array()) CheckArray(schema, instance, pointer, ref_depth, found);
  if (instance.is_object()) CheckObject(schema, instance, pointer, ref_depth, found);
  CheckCombinators(schema, instance, pointer, ref_depth, found);
}

// type, enum and const: the discriminating keywords (Found::discriminating).
void SchemaValidator::CheckValueKeywords(const json& schema, const json& instance,
                                         const std::string& pointer, std::vector<Found>& found) {
  if (const auto type = schema.find("type"); type != schema.end()) {
    const json names = type->is_array() ? *type : json::array({*type});
    bool matched = false;
    std::vector<std::string> wanted;
    for (const json& name : names) {
      wanted.push_back(name.get<std::string>());
      matched = matched || HasType(instance, wanted.back());
    }
    if (!matched) {
      std::string rule =
          wanted.size() == 1 && wanted[0] == "integer" && instance.is_number()
              ? "must be an integer"
              : "must be of type " + Join(wanted, " or ") + " (found " + TypeOf(instance) + ")";
      AddIssue(found, pointer, &instance, std::move(rule), true);
    }
  }

  if (const auto values = schema.find("enum"); values != schema.end()) {
    const bool ok = std::any_of(values->begin(), values->end(),
                                [&](const json& v) { return JsonEqual(v, instance); });
    if (!ok) {
      std::vector<std::string> listed;
      std::vector<std::string> strings;
      for (const json& v : *values) {
        listed.push_back(CompactJson(v));
        if (v.is_string()) strings.push_back(v.get<std::string>());
      }
      std::string rule = "must be one of [" + Join(listed, ", ") + "]";
      if (instance.is_string()) {
        const std::string closest = ClosestName(instance.get<std::string>(), strings);
        if (!closest.empty()) rule += "; did you mean \"" + closest + "\"?";
      }
      AddIssue(found, pointer, &instance, std::move(rule), true);
    }
  }

  if (const auto value = schema.find("const"); value != schema.end()) {
    if (!JsonEqual(*value, instance))
      AddIssue(found, pointer, &instance, "must be " + CompactJson(*value), true);
  }
}

// minimum, maximum, exclusiveMinimum, exclusiveMaximum.
void SchemaValidator::CheckNumberBounds(const json& schema, const json& instance,
                                        const std::string& pointer, std::vector<Found>& found) {
  struct Bound {
    const char* keyword;
    const char* op;
    bool (*fails)(int comparison);
  };
  static constexpr Bound kBounds[] = {
      {"minimum", ">=", [](int c) { return c < 0; }},
      {"maximum", "<=", [](int c) { return c > 0; }},
      {"exclusiveMinimum", ">", [](int c) { return c <= 0; }},
      {"exclusiveMaximum", "<", [](int c) { return c >= 0; }},
  };
  for (const Bound& bound : kBounds) {
    if (const auto limit = schema.find(bound.keyword); limit != schema.end()) {
      if (bound.fails(CompareNumbers(instance, *limit))) {
        AddIssue(found, pointer, &instance,
                 std::string("must be ") + bound.op + " " + Number(*limit), false);
      }
    }
  }
}

// minLength, maxLength (in code points) and pattern (with its x-pattern-rule message).
void SchemaValidator::CheckString(const json& schema, const json& instance,
                                  const std::string& pointer, std::vector<Found>& found) const {
  const std::string& text = instance.get_ref<const std::string&>();
  const std::size_t length = CodePoints(text);
  if (const auto min = schema.find("minLength"); min != schema.end()) {
    const auto n = min->get<std::size_t>();
    if (length < n) {
      AddIssue(found, pointer, &instance,
               n == 1 ? "must not be empty" : "must have at least " + Plural(n, "character"),
               false);
    }
  }
  if (const auto max = schema.find("maxLength"); max != schema.end()) {
    const auto n = max->get<std::size_t>();
    if (length > n)
      AddIssue(found, pointer, &instance, "must have at most " + Plural(n, "character"), false);
  }
  if (const auto pattern = schema.find("pattern"); pattern != schema.end()) {
    const std::string& source = pattern->get_ref<const std::string&>();
    if (!std::regex_search(text, patterns_.at(source))) {
      const auto rule = schema.find("x-pattern-rule");
      AddIssue(found, pointer, &instance,
               rule != schema.end() && rule->is_string()
                   ? rule->get<std::string>()
                   : "must match the pattern " + CompactJson(*pattern),
               false);
    }
  }
}

// minItems, maxItems and items.
void SchemaValidator::CheckArray(const json& schema, const json& instance,
                                 const std::string& pointer, int ref_depth,
                                 std::vector<Found>& found) const {
  if (const auto min = schema.find("minItems"); min != schema.end()) {
    const auto n = min->get<std::size_t>();
    if (instance.size() < n)
      AddIssue(found, pointer, &instance, "must have at least " + Plural(n, "item"), false);
  }
  if (const auto max = schema.find("maxItems"); max != schema.end()) {
    const auto n = max->get<std::size_t>();
    if (instance.size() > n)
      AddIssue(found, pointer, &instance, "must have at most " + Plural(n, "item"), false);
  }
  if (const auto items = schema.find("items"); items != schema.end()) {
    for (std::size_t i = 0; i < instance.size(); ++i) {
      Check(*items, instance[i], ChildPointer(pointer, i), ref_depth, found);
    }
  }
}

// properties, required and additionalProperties (an unknown key with "did you mean").
void SchemaValidator::CheckObject(const json& schema, const json& instance,
                                  const std::string& pointer, int ref_depth,
                                  std::vector<Found>& found) const {
  const auto properties = schema.find("properties");
  if (properties != schema.end()) {
    for (auto it = properties->begin(); it != properties->end(); ++it) {
      if (const auto member = instance.find(it.key()); member != instance.end()) {
        Check(it.value(), *member, ChildPointer(pointer, it.key()), ref_depth, found);
      }
    }
  }
  if (const auto required = schema.find("required"); required != schema.end()) {
    for (const json& name : *required) {
      const std::string& key = name.get_ref<const std::string&>();
      if (!instance.contains(key)) {
        AddIssue(found, ChildPointer(pointer, key), nullptr,
                 "required key '" + key + "' is missing", false);
      }
    }
  }
  if (const auto additional = schema.find("additionalProperties"); additional != schema.end()) {
    std::vector<std::string> allowed;
    if (properties != schema.end()) {
      for (auto it = properties->begin(); it != properties->end(); ++it)
        allowed.push_back(it.key());
    }
    for (auto member = instance.begin(); member != instance.end(); ++member) {
      if (properties != schema.end() && properties->contains(member.key())) continue;
      const std::string at = ChildPointer(pointer, member.key());
      if (additional->is_boolean() && !additional->get<bool>()) {
        std::string rule = "unknown key";
        rule += allowed.empty() ? " (no keys are allowed here)"
                                : " (allowed: " + Join(allowed, ", ") + ")";
        const std::string closest = ClosestName(member.key(), allowed);
        if (!closest.empty()) rule += "; did you mean '" + closest + "'?";
        AddIssue(found, at, &member.value(), std::move(rule), false);
      } else {
        Check(*additional, member.value(), at, ref_depth, found);
      }
    }
  }
}

// allOf, anyOf, oneOf, not and if/then/else.
void SchemaValidator::CheckCombinators(const json& schema, const json& instance,
                                       const std::string& pointer, int ref_depth,
                                       std::vector<Found>& found) const {
  if (const auto all = schema.find("allOf"); all != schema.end()) {
    for (const json& branch : *all) Check(branch, instance, pointer, ref_depth, found);
  }
  if (const auto any = schema.find("anyOf"); any != schema.end()) {
    CheckBranches(*any, false, instance, pointer, ref_depth, found);
  }
  if (const auto one = schema.find("oneOf"); one != schema.end()) {
    CheckBranches(*one, true, instance, pointer, ref_depth, found);
  }
  if (const auto negated = schema.find("not"); negated != schema.end()) {
    std::vector<Found> inner;
    Check(*negated, instance, pointer, ref_depth, inner);
    if (inner.empty()) {
      AddIssue(found, pointer, &instance, "must not match the schema " + CompactJson(*negated),
               false);
    }
  }
  if (const auto condition = schema.find("if"); condition != schema.end()) {
    std::vector<Found> inner;
    Check(*condition, instance, pointer, ref_depth, inner);
    const char* branch = inner.empty() ? "then" : "else";
    if (const auto next = schema.find(branch); next != schema.end()) {
      Check(*next, instance, pointer, ref_depth, found);
    }
  }
}

// anyOf / oneOf. When no branch matches, the issues worth showing are those of the branch the
// author most likely meant: a branch that fails on a discriminating keyword (type, const,
// enum) at the value itself or one of its direct members is taken as "not meant"; among the
// others the one with the fewest issues wins. When every branch fails that way, one summary
// issue lists what each alternative wanted.
void SchemaValidator::CheckBranches(const json& branches, bool exactly_one, const json& instance,
                                    const std::string& pointer, int ref_depth,
                                    std::vector<Found>& found) const {
  std::vector<std::vector<Found>> results(branches.size());
  std::vector<std::size_t> matching;
  for (std::size_t i = 0; i < branches.size(); ++i) {
    Check(branches[i], instance, pointer, ref_depth, results[i]);
    if (results[i].empty()) matching.push_back(i);
  }
  const std::string keyword = exactly_one ? "oneOf" : "anyOf";
  if (!matching.empty()) {
    if (exactly_one && matching.size() > 1) {
      std::vector<std::string> listed;
      for (std::size_t i : matching) listed.push_back(std::to_string(i));
      Found f;
      f.issue = {pointer, CompactJson(instance),
                 "must match exactly one alternative (" + keyword + "), but matches alternatives " +
                     Join(listed, ", ")};
      f.depth = PointerDepth(pointer);
      found.push_back(std::move(f));
    }
    return;
  }
  auto discarded = [&](const std::vector<Found>& issues) {
    return std::any_of(issues.begin(), issues.end(), [&](const Found& f) {
      return f.discriminating && f.depth <= PointerDepth(pointer) + 1;
    });
  };
  std::size_t best = branches.size();
  for (std::size_t i = 0; i < branches.size(); ++i) {
    if (discarded(results[i])) continue;
    if (best == branches.size() || results[i].size() < results[best].size()) best = i;
  }
  if (best < branches.size()) {
    for (Found& f : results[best]) found.push_back(std::move(f));
    return;
  }
  std::vector<std::string> wanted;
  for (std::size_t i = 0; i < branches.size(); ++i) {
    const ConfigIssue& first = results[i].front().issue;
    std::string text = "(" + std::to_string(i) + ") ";
    if (first.pointer != pointer) text += first.pointer + ": ";
    text += first.rule;
    wanted.push_back(std::move(text));
  }
  Found f;
  f.issue = {pointer, CompactJson(instance),
             "must match " + std::string(exactly_one ? "exactly one" : "at least one") +
                 " of the alternatives: " + Join(wanted, "; ")};
  f.discriminating = true;
  f.depth = PointerDepth(pointer);
  found.push_back(std::move(f));
}

}  // namespace interlock
