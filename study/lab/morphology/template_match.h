// Choosing a clump template for a measured aggregate: the inverse use of the shape indices.
//
// Peralta (2016, §3.3) picks clumps whose angularity index matches the Georgia aggregates
// (Table 3.2: AI 443–551°, FE 2.4–3.1 for the four quarries, as the issue quotes the table;
// our copy of the thesis text lacks its numbers). BestTemplateFor() does the same
// from a list of candidate templates: it analyses each (morphology.h) and, when stretching is
// allowed, also the candidate with its pebble centres stretched along its z axis by a factor
// s ≥ 1 (radii unchanged; a stretch that would detach a pebble is skipped), and returns the one
// nearest the targets in the normalised distance
//     d² = ((AI − AI*) / ai_scale)² + ((FE − FE*) / fe_scale)².
// The default scales are the half widths of the Georgia bands (54° and 0.35), so that a unit
// distance is "half a quarry band away" in either index.
//
// Stretching centres, not spheres, keeps the clump a union of spheres: it lengthens the clump
// along z and raises FE, but only until the top and bottom pebbles let go, so a family has a
// largest reachable FE: for the built-in thesis family 2.4 at s = 1.54 (2.0–2.1 for the 10- and
// 11-pebble clumps, whose mid-section pebbles widen every view), the bottom of the Georgia band.
// The match reports its own AI and FE: check them against the target, the nearest template may
// still be far (a Georgia FE of 2.75 needs a longer main unit than the thesis describes).
#pragma once

#include <string>
#include <vector>

#include "study/lab/clumps/clump_template.h"
#include "study/lab/morphology/morphology.h"

namespace interlock::morphology {

struct MatchOptions {
  bool stretch = true;         // also try stretched candidates
  double max_stretch = 2.0;    // largest stretch factor tried; >= 1
  int stretch_steps = 21;      // factors tried, evenly spaced over [1, max_stretch]; >= 2
  double ai_scale_deg = 54.0;  // AI difference counted as one unit of distance; > 0
  double fe_scale = 0.35;      // FE difference counted as one unit of distance; > 0
  MorphologyOptions morphology;
  void Validate() const;  // throws InputError naming the field
};

struct TemplateMatch {
  std::string candidate;        // name of the candidate it came from
  double stretch = 1.0;         // factor applied along z
  clumps::ClumpTemplate clump;  // the candidate, stretched (named "<name>" or "<name>@s1.35")
  MorphologyReport report;
  double distance = 0.0;  // normalised distance d to the targets
};

// The candidate pebble centres scaled by `factor` along z (radii unchanged).
clumps::ClumpTemplate StretchedAlongZ(const clumps::ClumpTemplate& clump, double factor);

// Throws InputError for no candidates, an invalid candidate, non-positive targets or invalid
// options.
TemplateMatch BestTemplateFor(double target_ai_deg, double target_fe,
                              const std::vector<clumps::ClumpTemplate>& candidates,
                              const MatchOptions& options = {});

}  // namespace interlock::morphology
