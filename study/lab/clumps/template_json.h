// User clump templates from JSON.
//
// One template:   {"name": "flat-4", "pebbles": [{"position": [0, 0, 0], "radius": 0.01}, ...]}
// Several:        {"templates": [ <template>, <template>, ... ]}
// Positions and radii are in metres. Every rule of ClumpTemplate::FindProblem() is checked, and
// each error is an InputError whose `where` is the JSON path of the offending value in dotted
// form, e.g. "templates[0].pebbles[3].radius" (a whole-pebble problem such as a detached pebble
// names "templates[0].pebbles[3]"), with the value and the rule; unknown keys are errors with a
// "did you mean" hint. The first error ends the parse.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "study/lab/clumps/clump_template.h"

namespace interlock::clumps {

// One template object; `path` prefixes the error locations ("" for a document that is the
// template itself, when locations start at "name" / "pebbles[0]...").
ClumpTemplate ParseClumpTemplate(const nlohmann::json& object, const std::string& path = "");

// A document holding either one template or {"templates": [...]} (at least one; names unique).
std::vector<ClumpTemplate> ParseClumpTemplates(const nlohmann::json& document);

}  // namespace interlock::clumps
