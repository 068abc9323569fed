// SchemaValidator: JSON Schema (draft 2020-12 / draft 7 semantics) for the subset of keywords
// Interlock's schemas use, on nlohmann-json. Debian ships no C++ schema validator, and the
// subset is small enough to be written, and tested against the official suite, here.
//
// Shaped for error reporting, not just a yes/no: Validate() collects every issue (never stops
// at the first), each with the JSON pointer of the offending value, the value found and the
// rule in words. For oneOf/anyOf it reports the issues of the branch the document most likely
// meant (see schema_validator.cc), or one summary when no branch stands out.
//
// Supported keywords: type (a name or an array of names; "integer" accepts 2.0 too), enum,
// const, minimum, maximum, exclusiveMinimum, exclusiveMaximum (numeric form), minLength,
// maxLength (in Unicode code points), pattern (std::regex ECMAScript, unanchored search),
// items (one schema for every element), minItems, maxItems, properties, required,
// additionalProperties (false or a schema), allOf, anyOf, oneOf, not, if/then/else, $ref to a
// fragment of the same document ("#/$defs/name", "#/definitions/name", "#"), boolean schemas.
// One kind of $ref outside the document is allowed and not followed: "tests/NAME.schema.json",
// a virtual test's parameters schema (configs/schema/tests/), which editors read and which the
// test itself checks with the same rules (its option declaration; `interlock check`); it
// validates every value here.
// Containers $defs and definitions; annotations $schema, $comment, title, description,
// default, examples are ignored; $id only at the root. Any other keyword makes the
// constructor throw, so that a schema never silently skips a check it appears to make.
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <vector>

#include "study/config/config_error.h"

namespace interlock {

class SchemaValidator {
 public:
  // Throws std::invalid_argument naming the place in the schema when it uses an unsupported
  // keyword, a $ref that does not resolve inside the document, a pattern std::regex rejects,
  // or a keyword whose value has the wrong shape.
  explicit SchemaValidator(nlohmann::json schema);

  // All the issues of `instance`; empty when it is valid.
  std::vector<ConfigIssue> Validate(const nlohmann::json& instance) const;

  const nlohmann::json& schema() const { return schema_; }

 private:
  // An issue plus whether it comes from a discriminating keyword (type, const, enum) at the
  // instance a branch was applied to or its direct members: a branch failing that way was
  // most likely not the one the author meant.
  struct Found {
    ConfigIssue issue;
    bool discriminating = false;
    std::size_t depth = 0;  // number of tokens in issue.pointer
  };

  void CheckSchema(const nlohmann::json& schema, const std::string& where);
  void Check(const nlohmann::json& schema, const nlohmann::json& instance,
             const std::string& pointer, int ref_depth, std::vector<Found>& found) const;
  static void AddIssue(std::vector<Found>& found, std::string at, const nlohmann::json* value,
                       std::string rule, bool discriminating);
  static void CheckValueKeywords(const nlohmann::json& schema, const nlohmann::json& instance,
                                 const std::string& pointer, std::vector<Found>& found);
  static void CheckNumberBounds(const nlohmann::json& schema, const nlohmann::json& instance,
                                const std::string& pointer, std::vector<Found>& found);
  void CheckString(const nlohmann::json& schema, const nlohmann::json& instance,
                   const std::string& pointer, std::vector<Found>& found) const;
  void CheckArray(const nlohmann::json& schema, const nlohmann::json& instance,
                  const std::string& pointer, int ref_depth, std::vector<Found>& found) const;
  void CheckObject(const nlohmann::json& schema, const nlohmann::json& instance,
                   const std::string& pointer, int ref_depth, std::vector<Found>& found) const;
  void CheckCombinators(const nlohmann::json& schema, const nlohmann::json& instance,
                        const std::string& pointer, int ref_depth,
                        std::vector<Found>& found) const;
  void CheckBranches(const nlohmann::json& branches, bool exactly_one,
                     const nlohmann::json& instance, const std::string& pointer, int ref_depth,
                     std::vector<Found>& found) const;
  const nlohmann::json& Resolve(const std::string& ref) const;

  nlohmann::json schema_;
  std::map<std::string, std::regex> patterns_;  // compiled once, keyed by the pattern text
};

}  // namespace interlock
