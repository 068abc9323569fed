// OptionSet<T>: the one declaration of a virtual test's options struct T. Each field is declared
// once — name, unit, default, range or allowed values, a one-line description — and that
// declaration drives everything else: reading the JSON parameters (absent -> the default;
// anything invalid -> a ConfigIssue naming the pointer, the value and the rule, every issue in
// one pass), the JSON Schema and the table `interlock describe` prints, and the resolved
// options the store records (ToJson). A value that breaks a rule is never replaced by the
// default silently: Read() reports it, and TypedVirtualTest::Run() refuses to run
// (typed_virtual_test.h).
//
// A declaration is a function-local static (no global mutable state):
//   const OptionSet<RibOptions>& RibOptionSet() {
//     static const OptionSet<RibOptions> set = OptionSet<RibOptions>("rib tensile test")
//         .Number("pull_velocity", &RibOptions::pull_velocity, "m/s", 0.05,
//                 OptionRange::OpenClosed(0, 10), "speed of each grip");
//     return set;
//   }
// Defaults live only in the declaration: the struct's fields have no initializers of their own
// (Defaults() fills them).
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "study/config/config_error.h"
#include "study/virtual_test/metric_info.h"

namespace interlock {

enum class OptionType { kNumber, kInteger, kBoolean, kString, kNumberList, kObject, kJson };

// "number", "integer", ... (the JSON Schema type names; "object" and "json" for the last two).
const char* ToString(OptionType type);

// A closed/open interval a number must lie in. Text(): "must be > 0", "must be in [0, 1)",
// numbers spelled with FormatNumber (engine/format.h). Only finite numbers are contained.
struct OptionRange {
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  bool lower_open = false;
  bool upper_open = false;
  static OptionRange Any();
  static OptionRange Positive();                        // (0, inf)
  static OptionRange NonNegative();                     // [0, inf)
  static OptionRange Closed(double lo, double hi);      // [lo, hi]
  static OptionRange HalfOpen(double lo, double hi);    // [lo, hi)
  static OptionRange OpenClosed(double lo, double hi);  // (lo, hi]
  static OptionRange Open(double lo, double hi);        // (lo, hi)
  bool Contains(double x) const;
  // "must be > 0", "must be >= 0", "must be <= 1", "must be in (0, 1000]", "must be finite".
  std::string Text() const;
  // The same without "must be " ("> 0", "in [0, 1)", "any"), for the describe table.
  std::string ShortText() const;
};

class OptionSetBase;

// What `interlock describe` prints and the JSON Schema is made of: one declared option.
struct OptionInfo {
  std::string name;
  OptionType type = OptionType::kNumber;
  std::string unit;  // SI unit ("m", "N", "Pa", "kg/m^3", "s"), "1" for a ratio, "" for none
  std::string description;        // one line
  nlohmann::json default_value;   // null when the default is computed (then default_rule says how)
  std::string default_rule;       // e.g. "the rib length"; empty when default_value is set
  OptionRange range;              // numbers, integers, number-list elements
  std::vector<std::string> choices;       // strings with a fixed set of values (empty: free text)
  const OptionSetBase* nested = nullptr;  // kObject
  // Non-empty for a family of numbered keys (IndexedNumbers): "x" for x0, x1, ...; the name is
  // then "x0, x1, ...".
  std::string index_prefix;
  // False for an option that never changes a figure the test reports (where files go, progress
  // lines): left out of the evaluation cache's key, so that two studies share their runs.
  bool changes_results = true;
};

// Whether `key` is `prefix` followed by an index (0, or digits without a leading zero); the
// index in *index.
bool IsIndexedKey(const std::string& key, const std::string& prefix, std::size_t* index);

// The type-erased face of a declaration: what describe, the schema and the design-space check
// use.
class OptionSetBase {
 public:
  virtual ~OptionSetBase() = default;
  const std::string& description() const { return description_; }
  const std::vector<OptionInfo>& infos() const { return infos_; }
  // The option a JSON pointer below the parameters names ("/geogrid/radius_multiplier"; an
  // element of a number list, "/x/0", names the list), or null.
  const OptionInfo* Find(const std::string& pointer_below_parameters) const;
  // JSON Schema (draft 2020-12) of the parameters object: type, minimum/exclusiveMinimum/...,
  // enum, default, description (with the unit), additionalProperties false, nested objects.
  nlohmann::json JsonSchema() const;
  // Human-readable table for `interlock describe TEST`: name, unit, default, range,
  // description; nested objects' options as "geogrid.radius_multiplier".
  std::string DescribeText() const;
  // `resolved` (ResolvedParameters) without the options declared OutsideResults(), nested
  // objects included: what identifies a run's figures (the evaluation cache's key).
  nlohmann::json WithoutNonResultOptions(const nlohmann::json& resolved) const;

 protected:
  explicit OptionSetBase(std::string description) : description_(std::move(description)) {}
  // Adds an option's info; throws std::logic_error for a name declared twice.
  void AddInfo(OptionInfo info);
  // Marks the option declared last as not changing any figure (OutsideResults()).
  void MarkLastOutsideResults();
  // "unknown key (allowed: a, b, c)", the names in alphabetical order.
  std::string UnknownKeyRule() const;

 private:
  std::string description_;
  std::vector<OptionInfo> infos_;
};

namespace option_detail {

// Shared by the field readers (option_set.cc).
void AddIssue(std::vector<ConfigIssue>* issues, std::string pointer, const nlohmann::json& value,
              std::string rule);
// Reads a number in `range`; false (and an issue) for anything else.
bool ReadNumber(const nlohmann::json& value, const std::string& pointer, const OptionRange& range,
                double* out, std::vector<ConfigIssue>* issues);
bool ReadInteger(const nlohmann::json& value, const std::string& pointer, int lower, int upper,
                 int* out, std::vector<ConfigIssue>* issues);
bool ReadBoolean(const nlohmann::json& value, const std::string& pointer, bool* out,
                 std::vector<ConfigIssue>* issues);
// "must be one of [\"a\", \"b\"] (did you mean 'a'?)" for a string not among `choices`.
bool ReadString(const nlohmann::json& value, const std::string& pointer,
                const std::vector<std::string>& choices, std::string* out,
                std::vector<ConfigIssue>* issues);
bool ReadNumberList(const nlohmann::json& value, const std::string& pointer,
                    const OptionRange& element_range, std::vector<double>* out,
                    std::vector<ConfigIssue>* issues);
nlohmann::json NumberJson(double x);  // a number, or null when it is not finite
// The schema of one option (option_set.cc).
nlohmann::json OptionSchema(const OptionInfo& info);

// One declared field of T, type-erased: how it is defaulted, read and written.
template <class T>
struct Field {
  std::function<void(T&)> set_default;
  // Reads the present `value` into the field; false when it added an issue (the field then
  // keeps its default).
  std::function<bool(const nlohmann::json& value, const std::string& pointer, T&,
                     std::vector<ConfigIssue>*)>
      read;
  std::function<nlohmann::json(const T&)> to_json;
  // A family of numbered keys (IndexedNumbers): reads all of them from the parameters.
  std::string index_prefix;
  std::function<bool(const nlohmann::json& parameters, const std::string& pointer, T&,
                     std::vector<ConfigIssue>*)>
      read_family;
};

// Reads the keys prefix0, prefix1, ... of `parameters` in index order (no gaps).
bool ReadIndexedNumbers(const nlohmann::json& parameters, const std::string& pointer,
                        const std::string& prefix, const OptionRange& range,
                        std::vector<double>* out, std::vector<ConfigIssue>* issues);

}  // namespace option_detail

template <class T>
class OptionSet : public OptionSetBase {
 public:
  using RuleFunction =
      std::function<void(const T& options, const std::string& pointer,
                         std::vector<ConfigIssue>* issues)>;
  using JsonCheck = std::function<void(const nlohmann::json& value, const std::string& pointer,
                                       std::vector<ConfigIssue>* issues)>;

  explicit OptionSet(std::string description) : OptionSetBase(std::move(description)) {}

  OptionSet& Number(std::string name, double T::*field, std::string unit, double default_value,
                    OptionRange range, std::string description);
  // A number whose default is computed from other options after reading (nullopt when absent;
  // null reads as absent).
  OptionSet& OptionalNumber(std::string name, std::optional<double> T::*field, std::string unit,
                            std::string default_rule, OptionRange range, std::string description);
  OptionSet& Integer(std::string name, int T::*field, std::string unit, int default_value,
                     int lower, int upper, std::string description);
  // An integer whose default is computed (nullopt when absent; null reads as absent).
  OptionSet& OptionalInteger(std::string name, std::optional<int> T::*field, std::string unit,
                             std::string default_rule, int lower, int upper,
                             std::string description);
  OptionSet& Boolean(std::string name, bool T::*field, bool default_value,
                     std::string description);
  // A string from a fixed set (choices non-empty) or free text (choices empty).
  OptionSet& String(std::string name, std::string T::*field, std::string default_value,
                    std::vector<std::string> choices, std::string description);
  OptionSet& NumberList(std::string name, std::vector<double> T::*field, std::string unit,
                        OptionRange element_range, std::string description);  // default []
  // Numbered keys prefix0, prefix1, ... (one design variable each), read into `field` in index
  // order; they must start at 0 and have no gaps. Default: none. ToJson writes them back as
  // keys.
  OptionSet& IndexedNumbers(std::string prefix, std::vector<double> T::*field, std::string unit,
                            OptionRange range, std::string description);
  // A nested object {"name": {...}} read with `nested` (which must outlive this set: a
  // function-local static).
  template <class U>
  OptionSet& Object(std::string name, U T::*field, const OptionSet<U>& nested,
                    std::string description);
  // The options of `nested` at this level (not under a key of their own), read into
  // (this->*field): the geogrid keys of rib_tensile sit beside its own. Its rules run too.
  template <class U>
  OptionSet& Include(U T::*field, const OptionSet<U>& nested);
  // Raw JSON kept as it is (e.g. inline clump templates, a sieve table), checked by `check`
  // (issues with pointers below `pointer`). Default: null (absent; null reads as absent).
  OptionSet& Json(std::string name, nlohmann::json T::*field, std::string description,
                  JsonCheck check);
  // A rule over several fields, run after all fields were read without issues.
  OptionSet& Rule(RuleFunction rule);
  // Marks the option declared just before as one that never changes a reported figure (a
  // directory for cached files, progress logging): it is kept out of the evaluation cache key.
  OptionSet& OutsideResults() {
    MarkLastOutsideResults();
    return *this;
  }

  T Defaults() const;
  // Reads every field (absent -> its default), reports EVERY issue (wrong type, out of range,
  // not one of the choices, unknown key with the allowed list), then the rules. Returns true
  // when no issue was added. `out` is fully assigned either way (invalid fields keep
  // defaults). `issues` may be null (the result still says whether there were any).
  bool Read(const nlohmann::json& parameters, const std::string& pointer, T* out,
            std::vector<ConfigIssue>* issues) const;
  // Every field, defaults filled in (OptionalNumber: null when still unset) — what the store
  // records as the evaluation's resolved options. Read(ToJson(x)) gives x back.
  nlohmann::json ToJson(const T& options) const;

 private:
  template <class>
  friend class OptionSet;
  OptionSet& Add(OptionInfo info, option_detail::Field<T> field);

  std::vector<option_detail::Field<T>> fields_;  // parallel to infos()
  std::map<std::string, std::size_t> index_;     // name -> position in fields_
  std::vector<RuleFunction> rules_;
};

// ---- Implementation ----

template <class T>
OptionSet<T>& OptionSet<T>::Add(OptionInfo info, option_detail::Field<T> field) {
  const std::string name = info.name;
  AddInfo(std::move(info));  // throws on a duplicate
  index_[name] = fields_.size();
  fields_.push_back(std::move(field));
  return *this;
}

template <class T>
OptionSet<T>& OptionSet<T>::Number(std::string name, double T::*field, std::string unit,
                                   double default_value, OptionRange range,
                                   std::string description) {
  OptionInfo info{std::move(name), OptionType::kNumber, std::move(unit), std::move(description),
                  option_detail::NumberJson(default_value), "", range, {}, nullptr, ""};
  option_detail::Field<T> f;
  f.set_default = [field, default_value](T& t) { t.*field = default_value; };
  f.read = [field, range](const nlohmann::json& v, const std::string& pointer, T& t,
                          std::vector<ConfigIssue>* issues) {
    return option_detail::ReadNumber(v, pointer, range, &(t.*field), issues);
  };
  f.to_json = [field](const T& t) { return option_detail::NumberJson(t.*field); };
  return Add(std::move(info), std::move(f));
}

template <class T>
OptionSet<T>& OptionSet<T>::OptionalNumber(std::string name, std::optional<double> T::*field,
                                           std::string unit, std::string default_rule,
                                           OptionRange range, std::string description) {
  OptionInfo info{std::move(name), OptionType::kNumber, std::move(unit), std::move(description),
                  nullptr, std::move(default_rule), range, {}, nullptr, ""};
  option_detail::Field<T> f;
  f.set_default = [field](T& t) { t.*field = std::nullopt; };
  f.read = [field, range](const nlohmann::json& v, const std::string& pointer, T& t,
                          std::vector<ConfigIssue>* issues) {
    if (v.is_null()) return true;
    double x = 0.0;
    if (!option_detail::ReadNumber(v, pointer, range, &x, issues)) return false;
    t.*field = x;
    return true;
  };
  f.to_json = [field](const T& t) {
    return (t.*field).has_value() ? option_detail::NumberJson(*(t.*field)) : nlohmann::json();
  };
  return Add(std::move(info), std::move(f));
}

template <class T>
OptionSet<T>& OptionSet<T>::Integer(std::string name, int T::*field, std::string unit,
                                    int default_value, int lower, int upper,
                                    std::string description) {
  OptionInfo info{std::move(name), OptionType::kInteger, std::move(unit), std::move(description),
                  default_value, "", OptionRange::Closed(lower, upper), {}, nullptr, ""};
  option_detail::Field<T> f;
  f.set_default = [field, default_value](T& t) { t.*field = default_value; };
  f.read = [field, lower, upper](const nlohmann::json& v, const std::string& pointer, T& t,
                                 std::vector<ConfigIssue>* issues) {
    return option_detail::ReadInteger(v, pointer, lower, upper, &(t.*field), issues);
  };
  f.to_json = [field](const T& t) { return nlohmann::json(t.*field); };
  return Add(std::move(info), std::move(f));
}

template <class T>
OptionSet<T>& OptionSet<T>::OptionalInteger(std::string name, std::optional<int> T::*field,
                                            std::string unit, std::string default_rule,
                                            int lower, int upper, std::string description) {
  OptionInfo info{std::move(name), OptionType::kInteger, std::move(unit), std::move(description),
                  nullptr, std::move(default_rule), OptionRange::Closed(lower, upper), {},
                  nullptr, ""};
  option_detail::Field<T> f;
  f.set_default = [field](T& t) { t.*field = std::nullopt; };
  f.read = [field, lower, upper](const nlohmann::json& v, const std::string& pointer, T& t,
                                 std::vector<ConfigIssue>* issues) {
    if (v.is_null()) return true;
    int n = 0;
    if (!option_detail::ReadInteger(v, pointer, lower, upper, &n, issues)) return false;
    t.*field = n;
    return true;
  };
  f.to_json = [field](const T& t) {
    return (t.*field).has_value() ? nlohmann::json(*(t.*field)) : nlohmann::json();
  };
  return Add(std::move(info), std::move(f));
}

template <class T>
OptionSet<T>& OptionSet<T>::Boolean(std::string name, bool T::*field, bool default_value,
                                    std::string description) {
  OptionInfo info{std::move(name), OptionType::kBoolean, "", std::move(description),
                  default_value, "", OptionRange::Any(), {}, nullptr, ""};
  option_detail::Field<T> f;
  f.set_default = [field, default_value](T& t) { t.*field = default_value; };
  f.read = [field](const nlohmann::json& v, const std::string& pointer, T& t,
                   std::vector<ConfigIssue>* issues) {
    return option_detail::ReadBoolean(v, pointer, &(t.*field), issues);
  };
  f.to_json = [field](const T& t) { return nlohmann::json(t.*field); };
  return Add(std::move(info), std::move(f));
}

template <class T>
OptionSet<T>& OptionSet<T>::String(std::string name, std::string T::*field,
                                   std::string default_value, std::vector<std::string> choices,
                                   std::string description) {
  OptionInfo info{std::move(name), OptionType::kString, "", std::move(description),
                  default_value, "", OptionRange::Any(), choices, nullptr, ""};
  option_detail::Field<T> f;
  f.set_default = [field, default_value](T& t) { t.*field = default_value; };
  f.read = [field, choices](const nlohmann::json& v, const std::string& pointer, T& t,
                            std::vector<ConfigIssue>* issues) {
    return option_detail::ReadString(v, pointer, choices, &(t.*field), issues);
  };
  f.to_json = [field](const T& t) { return nlohmann::json(t.*field); };
  return Add(std::move(info), std::move(f));
}

template <class T>
OptionSet<T>& OptionSet<T>::NumberList(std::string name, std::vector<double> T::*field,
                                       std::string unit, OptionRange element_range,
                                       std::string description) {
  OptionInfo info{std::move(name), OptionType::kNumberList, std::move(unit),
                  std::move(description), nlohmann::json::array(), "", element_range, {},
                  nullptr, ""};
  option_detail::Field<T> f;
  f.set_default = [field](T& t) { (t.*field).clear(); };
  f.read = [field, element_range](const nlohmann::json& v, const std::string& pointer, T& t,
                                  std::vector<ConfigIssue>* issues) {
    return option_detail::ReadNumberList(v, pointer, element_range, &(t.*field), issues);
  };
  f.to_json = [field](const T& t) {
    nlohmann::json list = nlohmann::json::array();
    for (double x : t.*field) list.push_back(option_detail::NumberJson(x));
    return list;
  };
  return Add(std::move(info), std::move(f));
}

template <class T>
OptionSet<T>& OptionSet<T>::IndexedNumbers(std::string prefix, std::vector<double> T::*field,
                                           std::string unit, OptionRange range,
                                           std::string description) {
  OptionInfo info{prefix + "0, " + prefix + "1, ...", OptionType::kNumber, std::move(unit),
                  std::move(description), nullptr, "none", range, {}, nullptr, prefix};
  option_detail::Field<T> f;
  f.set_default = [field](T& t) { (t.*field).clear(); };
  f.index_prefix = prefix;
  f.read_family = [field, prefix, range](const nlohmann::json& p, const std::string& pointer,
                                         T& t, std::vector<ConfigIssue>* issues) {
    return option_detail::ReadIndexedNumbers(p, pointer, prefix, range, &(t.*field), issues);
  };
  f.to_json = [field](const T& t) {
    nlohmann::json list = nlohmann::json::array();
    for (double x : t.*field) list.push_back(option_detail::NumberJson(x));
    return list;
  };
  return Add(std::move(info), std::move(f));
}

template <class T>
template <class U>
OptionSet<T>& OptionSet<T>::Object(std::string name, U T::*field, const OptionSet<U>& nested,
                                   std::string description) {
  OptionInfo info{std::move(name), OptionType::kObject, "", std::move(description),
                  nested.ToJson(nested.Defaults()), "", OptionRange::Any(), {}, &nested, ""};
  const OptionSet<U>* n = &nested;
  option_detail::Field<T> f;
  f.set_default = [field, n](T& t) { t.*field = n->Defaults(); };
  f.read = [field, n](const nlohmann::json& v, const std::string& pointer, T& t,
                      std::vector<ConfigIssue>* issues) {
    return n->Read(v, pointer, &(t.*field), issues);
  };
  f.to_json = [field, n](const T& t) { return n->ToJson(t.*field); };
  return Add(std::move(info), std::move(f));
}

template <class T>
template <class U>
OptionSet<T>& OptionSet<T>::Include(U T::*field, const OptionSet<U>& nested) {
  for (std::size_t i = 0; i < nested.fields_.size(); ++i) {
    const option_detail::Field<U> g = nested.fields_[i];
    option_detail::Field<T> f;
    f.set_default = [field, g](T& t) { g.set_default(t.*field); };
    f.read = [field, g](const nlohmann::json& v, const std::string& pointer, T& t,
                        std::vector<ConfigIssue>* issues) {
      return g.read(v, pointer, t.*field, issues);
    };
    f.to_json = [field, g](const T& t) { return g.to_json(t.*field); };
    Add(nested.infos()[i], std::move(f));
  }
  for (const auto& rule : nested.rules_) {
    rules_.push_back([field, rule](const T& t, const std::string& pointer,
                                   std::vector<ConfigIssue>* issues) {
      rule(t.*field, pointer, issues);
    });
  }
  return *this;
}

template <class T>
OptionSet<T>& OptionSet<T>::Json(std::string name, nlohmann::json T::*field,
                                 std::string description, JsonCheck check) {
  OptionInfo info{std::move(name), OptionType::kJson, "", std::move(description), nullptr, "",
                  OptionRange::Any(), {}, nullptr, ""};
  option_detail::Field<T> f;
  f.set_default = [field](T& t) { t.*field = nullptr; };
  f.read = [field, check](const nlohmann::json& v, const std::string& pointer, T& t,
                          std::vector<ConfigIssue>* issues) {
    if (v.is_null()) return true;
    if (check) {
      std::vector<ConfigIssue> found;
      check(v, pointer, &found);
      if (!found.empty()) {
        if (issues) issues->insert(issues->end(), found.begin(), found.end());
        return false;
      }
    }
    t.*field = v;
    return true;
  };
  f.to_json = [field](const T& t) { return t.*field; };
  return Add(std::move(info), std::move(f));
}

template <class T>
OptionSet<T>& OptionSet<T>::Rule(RuleFunction rule) {
  rules_.push_back(std::move(rule));
  return *this;
}

template <class T>
T OptionSet<T>::Defaults() const {
  T t{};
  for (const auto& f : fields_) f.set_default(t);
  return t;
}

template <class T>
bool OptionSet<T>::Read(const nlohmann::json& parameters, const std::string& pointer, T* out,
                        std::vector<ConfigIssue>* issues) const {
  *out = Defaults();
  std::vector<ConfigIssue> found;
  if (!parameters.is_object()) {
    option_detail::AddIssue(&found, pointer, parameters, "must be an object");
  } else {
    for (const auto& [key, value] : parameters.items()) {
      const std::string at = pointer + "/" + key;
      const auto it = index_.find(key);
      if (it != index_.end() && fields_[it->second].read) {
        fields_[it->second].read(value, at, *out, &found);
        continue;
      }
      bool in_family = false;
      std::size_t index = 0;
      for (const auto& f : fields_) {
        in_family = in_family || (f.read_family && IsIndexedKey(key, f.index_prefix, &index));
      }
      if (!in_family) option_detail::AddIssue(&found, at, value, UnknownKeyRule());
    }
    for (const auto& f : fields_) {
      if (f.read_family) f.read_family(parameters, pointer, *out, &found);
    }
  }
  if (found.empty()) {
    for (const auto& rule : rules_) rule(*out, pointer, &found);
  }
  const bool ok = found.empty();
  if (issues) issues->insert(issues->end(), found.begin(), found.end());
  return ok;
}

template <class T>
nlohmann::json OptionSet<T>::ToJson(const T& options) const {
  nlohmann::json j = nlohmann::json::object();
  for (std::size_t i = 0; i < fields_.size(); ++i) {
    const nlohmann::json value = fields_[i].to_json(options);
    if (fields_[i].read_family) {
      for (std::size_t k = 0; k < value.size(); ++k) {
        j[fields_[i].index_prefix + std::to_string(k)] = value[k];
      }
    } else {
      j[infos()[i].name] = value;
    }
  }
  return j;
}

}  // namespace interlock
