#include "study/lab/morphology/template_match.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "engine/error.h"

namespace interlock::morphology {
namespace {

void RequirePositive(const char* field, double value) {
  if (!std::isfinite(value) || value <= 0.0) {
    throw InputError(field, fmt::format("{}", value), "must be positive and finite");
  }
}

}  // namespace

void MatchOptions::Validate() const {
  if (!std::isfinite(max_stretch) || max_stretch < 1.0 || max_stretch > 100.0) {
    throw InputError("match max_stretch", fmt::format("{}", max_stretch), "must be 1 to 100");
  }
  if (stretch_steps < 2 || stretch_steps > 10000) {
    throw InputError("match stretch_steps", std::to_string(stretch_steps), "must be 2 to 10000");
  }
  RequirePositive("match ai_scale_deg", ai_scale_deg);
  RequirePositive("match fe_scale", fe_scale);
  morphology.Validate();
}

clumps::ClumpTemplate StretchedAlongZ(const clumps::ClumpTemplate& clump, double factor) {
  clumps::ClumpTemplate stretched = clump;
  for (clumps::Pebble& p : stretched.pebbles) p.position.z *= factor;
  if (factor != 1.0) stretched.name = fmt::format("{}@s{:.3g}", clump.name, factor);
  return stretched;
}

TemplateMatch BestTemplateFor(double target_ai_deg, double target_fe,
                              const std::vector<clumps::ClumpTemplate>& candidates,
                              const MatchOptions& options) {
  RequirePositive("target angularity index", target_ai_deg);
  if (!std::isfinite(target_fe) || target_fe < 1.0) {
    throw InputError("target flat and elongated ratio", fmt::format("{}", target_fe),
                     "must be at least 1 (longest over shortest dimension)");
  }
  options.Validate();
  if (candidates.empty()) throw InputError("candidates", "0 templates", "needs a candidate");
  TemplateMatch best;
  best.distance = std::numeric_limits<double>::infinity();
  for (const clumps::ClumpTemplate& candidate : candidates) {
    candidate.Validate();
    const int steps = options.stretch ? options.stretch_steps : 1;
    for (int k = 0; k < steps; ++k) {
      const double s = steps == 1 ? 1.0 : 1.0 + (options.max_stretch - 1.0) * k / (steps - 1);
      clumps::ClumpTemplate clump = StretchedAlongZ(candidate, s);
      // Larger stretches only pull the pebbles further apart: stop at the first that detaches.
      if (clump.FindProblem()) break;
      const MorphologyReport report = Analyze(clump.pebbles, options.morphology);
      const double dai = (report.angularity_index_deg - target_ai_deg) / options.ai_scale_deg;
      const double dfe = (report.flat_elongated_ratio - target_fe) / options.fe_scale;
      const double distance = std::sqrt(dai * dai + dfe * dfe);
      if (distance < best.distance) {
        best = TemplateMatch{candidate.name, s, std::move(clump), report, distance};
      }
    }
  }
  return best;
}

}  // namespace interlock::morphology
