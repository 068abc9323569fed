// From a study document to a StudySpec: schema validation (configs/schema/study.schema.json,
// embedded in the binary at build time), then the semantic rules a schema cannot state, all
// issues collected with their JSON pointers.
//
// Semantic rules (each issue located at the value to change):
//  - sections a kind does not use are errors, not silently ignored ("search" in a sweep);
//  - variables: lower < upper, lower <= initial <= upper, integer bounds are integers,
//    categorical variables have choices and no bounds, names and paths unique, paths under
//    /test/parameters/;
//  - sweep: "points" only for latin_hypercube, "levels" only for grid;
//  - search: a known derivative-free NLopt algorithm; local_algorithm exactly when the
//    algorithm takes one (G_MLSL, G_MLSL_LDS, AUGLAG, AUGLAG_EQ) and then a local one;
//    constraints only with algorithms that support them; population only where used;
//    only continuous variables (integer and categorical ones are for sweeps);
//  - calibrate: a relative tolerance needs a non-zero target.
// The semantic pass runs only on a schema-valid document (it relies on the shapes the schema
// guarantees); a document whose only schema issues are unknown keys is parsed without them,
// otherwise a document with schema issues gets the semantic checks of its clean sections.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "study/config/config_error.h"
#include "study/config/schema_validator.h"
#include "study/config/study_spec.h"

namespace interlock {

// The study schema's text as built into the binary.
std::string_view StudySchemaText();

// The validator for it, built once (immutable afterwards).
const SchemaValidator& StudySchemaValidator();

// Appends every issue found to `issues`; the returned spec is meaningful only when none was
// added.
StudySpec ParseStudy(const nlohmann::json& document, std::vector<ConfigIssue>& issues);

// The same, and says in `whole` whether the spec holds the whole document despite the issues:
// true when the schema found nothing but unknown keys (the spec is parsed without them) and
// the rest are semantic issues (a bound, an algorithm). Then the checks that need the test
// can still run on it (study/runner/design_space_check.h), so that `interlock check` reports
// a misspelt key, a bad bound and a bad test parameter in one pass. False when the structure
// is broken (a missing or mistyped member): the spec is then empty.
StudySpec ParseStudy(const nlohmann::json& document, std::vector<ConfigIssue>& issues,
                     bool* whole);

// LoadConfigFile + ParseStudy; throws ConfigError (file named) when there is any issue.
StudySpec LoadStudyFile(const std::string& path);

}  // namespace interlock
