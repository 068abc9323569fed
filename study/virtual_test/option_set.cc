#include "study/virtual_test/option_set.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>
#include <sstream>

#include "engine/format.h"
#include "study/text/closest_name.h"

namespace interlock {

const char* ToString(OptionType type) {
  switch (type) {
    case OptionType::kNumber: return "number";
    case OptionType::kInteger: return "integer";
    case OptionType::kBoolean: return "boolean";
    case OptionType::kString: return "string";
    case OptionType::kNumberList: return "number list";
    case OptionType::kObject: return "object";
    case OptionType::kJson: return "json";
  }
  return "?";
}

// ---- OptionRange ----

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

OptionRange OptionRange::Any() { return {}; }
OptionRange OptionRange::Positive() { return {0.0, kInf, true, false}; }
OptionRange OptionRange::NonNegative() { return {0.0, kInf, false, false}; }
OptionRange OptionRange::Closed(double lo, double hi) { return {lo, hi, false, false}; }
OptionRange OptionRange::HalfOpen(double lo, double hi) { return {lo, hi, false, true}; }
OptionRange OptionRange::OpenClosed(double lo, double hi) { return {lo, hi, true, false}; }
OptionRange OptionRange::Open(double lo, double hi) { return {lo, hi, true, true}; }

bool OptionRange::Contains(double x) const {
  if (!std::isfinite(x)) return false;
  const bool above = lower_open ? x > lower : x >= lower;
  const bool below = upper_open ? x < upper : x <= upper;
  return above && below;
}

std::string OptionRange::ShortText() const {
  const bool has_lower = std::isfinite(lower);
  const bool has_upper = std::isfinite(upper);
  if (has_lower && has_upper) {
    return std::string("in ") + (lower_open ? "(" : "[") + FormatNumber(lower) + ", " +
           FormatNumber(upper) + (upper_open ? ")" : "]");
  }
  if (has_lower) return (lower_open ? "> " : ">= ") + FormatNumber(lower);
  if (has_upper) return (upper_open ? "< " : "<= ") + FormatNumber(upper);
  return "finite";
}

std::string OptionRange::Text() const { return "must be " + ShortText(); }

bool IsIndexedKey(const std::string& key, const std::string& prefix, std::size_t* index) {
  if (prefix.empty() || key.size() <= prefix.size() || key.compare(0, prefix.size(), prefix) != 0) {
    return false;
  }
  const std::string digits = key.substr(prefix.size());
  if (digits.size() > 6 || digits.find_first_not_of("0123456789") != std::string::npos ||
      (digits.size() > 1 && digits[0] == '0')) {
    return false;
  }
  *index = std::stoul(digits);
  return true;
}

// ---- Field readers ----

namespace option_detail {

void AddIssue(std::vector<ConfigIssue>* issues, std::string pointer, const nlohmann::json& value,
              std::string rule) {
  if (issues) issues->push_back({std::move(pointer), value.dump(), std::move(rule)});
}

nlohmann::json NumberJson(double x) { return std::isfinite(x) ? nlohmann::json(x) : nullptr; }

bool ReadNumber(const nlohmann::json& value, const std::string& pointer, const OptionRange& range,
                double* out, std::vector<ConfigIssue>* issues) {
  if (!value.is_number()) {
    AddIssue(issues, pointer, value, "must be a number");
    return false;
  }
  const double x = value.get<double>();
  if (!range.Contains(x)) {
    AddIssue(issues, pointer, value, range.Text());
    return false;
  }
  *out = x;
  return true;
}

bool ReadInteger(const nlohmann::json& value, const std::string& pointer, int lower, int upper,
                 int* out, std::vector<ConfigIssue>* issues) {
  const std::string rule = "must be an integer in [" + std::to_string(lower) + ", " +
                           std::to_string(upper) + "]";
  bool ok = value.is_number_integer();
  if (ok && value.is_number_unsigned()) {
    const std::uint64_t u = value.get<std::uint64_t>();
    ok = upper >= 0 && u <= static_cast<std::uint64_t>(upper) &&
         (lower <= 0 || u >= static_cast<std::uint64_t>(lower));
  } else if (ok) {
    ok = value.get<std::int64_t>() >= lower && value.get<std::int64_t>() <= upper;
  }
  if (!ok) {
    AddIssue(issues, pointer, value, rule);
    return false;
  }
  *out = value.get<int>();
  return true;
}

bool ReadBoolean(const nlohmann::json& value, const std::string& pointer, bool* out,
                 std::vector<ConfigIssue>* issues) {
  if (!value.is_boolean()) {
    AddIssue(issues, pointer, value, "must be true or false");
    return false;
  }
  *out = value.get<bool>();
  return true;
}

namespace {

bool StartsWithIgnoringCase(const std::string& text, const std::string& prefix) {
  if (prefix.empty() || prefix.size() >= text.size()) return false;
  for (std::size_t i = 0; i < prefix.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(text[i])) !=
        std::tolower(static_cast<unsigned char>(prefix[i]))) {
      return false;
    }
  }
  return true;
}

// The choice a misspelt `name` most likely meant: the only choice that starts with it (a
// truncated "TX190" is as close by edit distance to "TX140" as to "TX190L"), else the closest
// by edit distance (closest_name.h), else "".
std::string Suggestion(const std::string& name, const std::vector<std::string>& choices) {
  std::vector<std::string> starting;
  for (const std::string& c : choices) {
    if (StartsWithIgnoringCase(c, name)) starting.push_back(c);
  }
  if (starting.size() == 1) return starting.front();
  return ClosestName(name, choices);
}

}  // namespace

bool ReadString(const nlohmann::json& value, const std::string& pointer,
                const std::vector<std::string>& choices, std::string* out,
                std::vector<ConfigIssue>* issues) {
  std::string list;  // ["a", "b"]
  for (const std::string& c : choices) {
    list += (list.empty() ? "" : ", ") + nlohmann::json(c).dump();
  }
  if (!value.is_string()) {
    AddIssue(issues, pointer, value,
             choices.empty() ? "must be a string" : "must be one of [" + list + "]");
    return false;
  }
  const std::string s = value.get<std::string>();
  if (!choices.empty() && std::find(choices.begin(), choices.end(), s) == choices.end()) {
    std::string rule = "must be one of [" + list + "]";
    const std::string guess = Suggestion(s, choices);
    if (!guess.empty()) rule += " (did you mean '" + guess + "'?)";
    AddIssue(issues, pointer, value, rule);
    return false;
  }
  *out = s;
  return true;
}

bool ReadNumberList(const nlohmann::json& value, const std::string& pointer,
                    const OptionRange& element_range, std::vector<double>* out,
                    std::vector<ConfigIssue>* issues) {
  if (!value.is_array()) {
    AddIssue(issues, pointer, value, "must be an array of numbers");
    return false;
  }
  std::vector<double> list(value.size());
  bool ok = true;
  for (std::size_t i = 0; i < value.size(); ++i) {
    ok = ReadNumber(value[i], pointer + "/" + std::to_string(i), element_range, &list[i],
                    issues) &&
         ok;
  }
  if (ok) *out = std::move(list);
  return ok;
}

bool ReadIndexedNumbers(const nlohmann::json& parameters, const std::string& pointer,
                        const std::string& prefix, const OptionRange& range,
                        std::vector<double>* out, std::vector<ConfigIssue>* issues) {
  std::map<std::size_t, double> found;
  bool ok = true;
  for (const auto& [key, value] : parameters.items()) {
    std::size_t index = 0;
    if (!IsIndexedKey(key, prefix, &index)) continue;
    double x = 0.0;
    if (ReadNumber(value, pointer + "/" + key, range, &x, issues)) found[index] = x;
    else ok = false;
  }
  if (!ok) return false;
  std::vector<double> list;
  for (const auto& [index, x] : found) {
    if (index != list.size()) {
      AddIssue(issues, pointer + "/" + prefix + std::to_string(list.size()), nullptr,
               "missing: the keys " + prefix + "0, " + prefix + "1, ... must start at " +
                   prefix + "0 and have no gaps");
      return false;
    }
    list.push_back(x);
  }
  *out = std::move(list);
  return true;
}

nlohmann::json OptionSchema(const OptionInfo& info) {
  nlohmann::json s = nlohmann::json::object();
  std::string description = info.description;
  if (!info.unit.empty()) description += " [" + info.unit + "]";
  if (!info.default_rule.empty()) description += " (default: " + info.default_rule + ")";
  auto bounds = [](const OptionRange& r, nlohmann::json& into) {
    if (std::isfinite(r.lower)) into[r.lower_open ? "exclusiveMinimum" : "minimum"] = r.lower;
    if (std::isfinite(r.upper)) into[r.upper_open ? "exclusiveMaximum" : "maximum"] = r.upper;
  };
  switch (info.type) {
    case OptionType::kNumber:
      s["type"] = info.default_value.is_null() ? nlohmann::json{"number", "null"}
                                               : nlohmann::json("number");
      bounds(info.range, s);
      break;
    case OptionType::kInteger:
      s["type"] = info.default_value.is_null() ? nlohmann::json{"integer", "null"}
                                               : nlohmann::json("integer");
      bounds(info.range, s);
      break;
    case OptionType::kBoolean:
      s["type"] = "boolean";
      break;
    case OptionType::kString:
      s["type"] = "string";
      if (!info.choices.empty()) s["enum"] = info.choices;
      break;
    case OptionType::kNumberList: {
      s["type"] = "array";
      nlohmann::json items = {{"type", "number"}};
      bounds(info.range, items);
      s["items"] = items;
      break;
    }
    case OptionType::kObject:
      s = info.nested->JsonSchema();
      break;
    case OptionType::kJson:
      break;  // any JSON; its own check runs in Read()
  }
  s["description"] = description;
  if (!info.default_value.is_null()) s["default"] = info.default_value;
  return s;
}

}  // namespace option_detail

// ---- OptionSetBase ----

void OptionSetBase::AddInfo(OptionInfo info) {
  for (const OptionInfo& i : infos_) {
    if (i.name == info.name) {
      throw std::logic_error("option '" + info.name + "' declared twice in '" + description_ +
                             "'");
    }
  }
  infos_.push_back(std::move(info));
}

std::string OptionSetBase::UnknownKeyRule() const {
  std::set<std::string> names;
  for (const OptionInfo& i : infos_) names.insert(i.name);
  std::string allowed;
  for (const std::string& n : names) allowed += (allowed.empty() ? "" : ", ") + n;
  return "unknown key (allowed: " + allowed + ")";
}

const OptionInfo* OptionSetBase::Find(const std::string& pointer) const {
  if (pointer.empty() || pointer[0] != '/') return nullptr;
  const std::size_t end = pointer.find('/', 1);
  std::string token = pointer.substr(1, end == std::string::npos ? std::string::npos : end - 1);
  // RFC 6901 unescaping: ~1 is '/', ~0 is '~'.
  for (std::size_t k = 0; (k = token.find('~', k)) != std::string::npos; ++k) {
    if (k + 1 < token.size() && token[k + 1] == '1') token.replace(k, 2, "/");
    else if (k + 1 < token.size() && token[k + 1] == '0') token.replace(k, 2, "~");
  }
  const std::string rest = end == std::string::npos ? "" : pointer.substr(end);
  for (const OptionInfo& i : infos_) {
    std::size_t index = 0;
    if (!i.index_prefix.empty() && rest.empty() && IsIndexedKey(token, i.index_prefix, &index)) {
      return &i;
    }
    if (i.name != token) continue;
    if (rest.empty()) return &i;
    if (i.type == OptionType::kObject && i.nested) return i.nested->Find(rest);
    if (i.type == OptionType::kNumberList && rest.size() > 1 &&
        rest.find_first_not_of("0123456789", 1) == std::string::npos) {
      return &i;
    }
    if (i.type == OptionType::kJson) return &i;  // somewhere inside the raw JSON
    return nullptr;
  }
  return nullptr;
}

nlohmann::json OptionSetBase::JsonSchema() const {
  nlohmann::json properties = nlohmann::json::object();
  nlohmann::json patterns = nlohmann::json::object();
  for (const OptionInfo& i : infos_) {
    if (i.index_prefix.empty()) {
      properties[i.name] = option_detail::OptionSchema(i);
    } else {
      nlohmann::json s = option_detail::OptionSchema(i);
      s["type"] = "number";  // each key is one number
      patterns["^" + i.index_prefix + "(0|[1-9][0-9]*)$"] = s;
    }
  }
  nlohmann::json schema = {{"type", "object"},
                           {"description", description_},
                           {"properties", properties},
                           {"additionalProperties", false}};
  if (!patterns.empty()) schema["patternProperties"] = patterns;
  return schema;
}

namespace {

struct Row {
  std::string name, unit, default_text, allowed, description;
};

void CollectRows(const OptionSetBase& set, const std::string& prefix, std::vector<Row>* rows) {
  for (const OptionInfo& i : set.infos()) {
    if (i.type == OptionType::kObject && i.nested) {
      CollectRows(*i.nested, prefix + i.name + ".", rows);
      continue;
    }
    Row r;
    r.name = prefix + i.name;
    r.unit = i.unit.empty() ? "-" : i.unit;
    if (!i.default_rule.empty()) {
      r.default_text = i.default_rule;
    } else if (i.type == OptionType::kNumber && i.default_value.is_number()) {
      r.default_text = FormatNumber(i.default_value.get<double>());
    } else {
      r.default_text = i.default_value.is_null() ? "(none)" : i.default_value.dump();
    }
    switch (i.type) {
      case OptionType::kNumber: r.allowed = i.range.ShortText(); break;
      case OptionType::kInteger:
        r.allowed = "integer " + i.range.ShortText();
        break;
      case OptionType::kBoolean: r.allowed = "true, false"; break;
      case OptionType::kString: {
        std::string list;
        for (const std::string& c : i.choices) list += (list.empty() ? "" : ", ") + c;
        r.allowed = i.choices.empty() ? "text" : "one of " + list;
        break;
      }
      case OptionType::kNumberList: r.allowed = "numbers " + i.range.ShortText(); break;
      case OptionType::kObject: r.allowed = "object"; break;
      case OptionType::kJson: r.allowed = "JSON"; break;
    }
    r.description = i.description;
    rows->push_back(std::move(r));
  }
}

}  // namespace

std::string OptionSetBase::DescribeText() const {
  std::vector<Row> rows;
  rows.push_back({"option", "unit", "default", "allowed", "description"});
  CollectRows(*this, "", &rows);
  // Columns in characters (UTF-8: "λ", "×" are one each), not bytes.
  auto length = [](const std::string& s) {
    std::size_t n = 0;
    for (unsigned char c : s) n += (c & 0xC0) != 0x80;
    return n;
  };
  std::size_t w[4] = {0, 0, 0, 0};
  for (const Row& r : rows) {
    w[0] = std::max(w[0], length(r.name));
    w[1] = std::max(w[1], length(r.unit));
    w[2] = std::max(w[2], length(r.default_text));
    w[3] = std::max(w[3], length(r.allowed));
  }
  auto pad = [&](const std::string& s, std::size_t width) {
    return s + std::string(width > length(s) ? width - length(s) : 0, ' ');
  };
  std::ostringstream out;
  out << description_ << "\n";
  for (const Row& r : rows) {
    out << "  " << pad(r.name, w[0]) << "  " << pad(r.unit, w[1]) << "  "
        << pad(r.default_text, w[2]) << "  " << pad(r.allowed, w[3]) << "  " << r.description
        << "\n";
  }
  return out.str();
}

void OptionSetBase::MarkLastOutsideResults() {
  if (infos_.empty()) throw std::logic_error("OutsideResults() before any option");
  infos_.back().changes_results = false;
}

nlohmann::json OptionSetBase::WithoutNonResultOptions(const nlohmann::json& resolved) const {
  if (!resolved.is_object()) return resolved;
  nlohmann::json out = resolved;
  for (const OptionInfo& info : infos_) {
    if (!info.changes_results) {
      out.erase(info.name);
    } else if (info.nested && out.contains(info.name)) {
      out[info.name] = info.nested->WithoutNonResultOptions(out[info.name]);
    }
  }
  return out;
}

}  // namespace interlock
