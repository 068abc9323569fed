// `interlock morphology`: the UIAIA shape indices of clump templates (study/lab/morphology/).
//
// Prints the angularity index AI, flat and elongated ratio FE and surface texture index ST of
// each template named: a built-in ("peralta-6"), or a JSON file holding one template or
// {"templates": [...]} (study/lab/clumps/template_json.h); all built-ins when none is named. With
// --target-ai and --target-fe it also names the template (and stretch along z) nearest those
// targets among the aggregate templates listed (study/lab/morphology/template_match.h).
#include <fmt/format.h>

#include <filesystem>
#include <string>
#include <vector>

#include "engine/error.h"
#include "app/commands.h"
#include "study/lab/clumps/builtin_templates.h"
#include "study/lab/clumps/template_json.h"
#include "study/config/config_error.h"
#include "study/config/config_file.h"
#include "study/lab/morphology/morphology.h"
#include "study/lab/morphology/template_match.h"

namespace interlock::cli {
namespace {

struct MorphologyArgs {
  std::vector<std::string> sources;
  int resolution = 200;
  double target_ai = 0.0;
  double target_fe = 0.0;
};

std::string BuiltinList() {
  std::string list;
  for (const std::string& name : clumps::BuiltinTemplateNames()) {
    list += (list.empty() ? "" : ", ") + name;
  }
  return list;
}

bool IsFile(const std::string& source) {
  return source.ends_with(".json") || std::filesystem::is_regular_file(source);
}

// The templates a file holds; its errors are printed with the file name, exit status 2.
std::vector<clumps::ClumpTemplate> LoadFile(const std::string& path) {
  try {
    return clumps::ParseClumpTemplates(LoadConfigFile(path).document);
  } catch (const ConfigError& e) {
    fmt::print(stderr, "{}\n", e.what());
  } catch (const InputError& e) {
    fmt::print(stderr, "{}: {}\n", path, e.what());
  }
  throw ExitCode{kExitBadInput};
}

void RunMorphology(const MorphologyArgs& a) {
  morphology::MorphologyOptions options;
  options.silhouette.resolution = a.resolution;
  options.Validate();
  std::vector<clumps::ClumpTemplate> templates;
  // Plates are tools, not aggregate: analysed when listed, but never a match candidate.
  std::vector<clumps::ClumpTemplate> candidates;
  const bool all_builtins = a.sources.empty();
  const std::vector<std::string> sources =
      all_builtins ? clumps::BuiltinTemplateNames() : a.sources;
  for (const std::string& source : sources) {
    std::vector<clumps::ClumpTemplate> found =
        IsFile(source) ? LoadFile(source)
                       : std::vector<clumps::ClumpTemplate>{clumps::BuiltinTemplate(source)};
    for (clumps::ClumpTemplate& t : found) {
      t.Validate();
      if (!all_builtins || (t.name != "surcharge-66" && t.name != "loading-plate")) {
        candidates.push_back(t);
      }
      templates.push_back(std::move(t));
    }
  }

  fmt::print(
      "Shape indices at {} pixels across each clump: AI (Rao et al. 2002), FE (Rao et al. "
      "2001), ST (Pan & Tutumluer 2007)\n",
      a.resolution);
  fmt::print("{:<16} {:>7} {:>9} {:>6} {:>7}   {:>21}   {:>9}\n", "template", "pebbles", "AI (deg)",
             "FE", "ST (%)", "AI front/top/side", "size (mm)");
  for (const clumps::ClumpTemplate& t : templates) {
    const morphology::MorphologyReport r = morphology::Analyze(t.pebbles, options);
    fmt::print("{:<16} {:>7} {:>9.1f} {:>6.2f} {:>7.2f}   {:>21}   {:>9.1f}\n", t.name,
               t.pebbles.size(), r.angularity_index_deg, r.flat_elongated_ratio,
               r.surface_texture_index,
               fmt::format("{:.0f} / {:.0f} / {:.0f}", r.views[0].angularity_deg,
                           r.views[1].angularity_deg, r.views[2].angularity_deg),
               1e3 * t.LargestDimension());
  }

  if (a.target_ai > 0.0 || a.target_fe > 0.0) {
    if (candidates.empty()) {
      throw InputError("--target-ai/--target-fe", "(no candidates)",
                       "needs at least one aggregate template to choose from");
    }
    morphology::MatchOptions match;
    match.morphology = options;
    const morphology::TemplateMatch best =
        morphology::BestTemplateFor(a.target_ai, a.target_fe, candidates, match);
    fmt::print(
        "\nNearest to AI {:.0f} deg, FE {:.2f}: {} (from {}, pebble centres stretched {:.3g}x "
        "along z): AI {:.1f} deg, FE {:.2f}, distance {:.2f} (1 = {:.0f} deg in AI or "
        "{:.2f} in FE)\n",
        a.target_ai, a.target_fe, best.clump.name, best.candidate, best.stretch,
        best.report.angularity_index_deg, best.report.flat_elongated_ratio, best.distance,
        match.ai_scale_deg, match.fe_scale);
  }
}

}  // namespace

void AddMorphologyCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "morphology",
      "Shape indices (AI, FE, ST) of clump templates: built-in names or JSON files "
      "(all built-ins when none is given)");
  auto args = std::make_shared<MorphologyArgs>();
  cmd->add_option("TEMPLATE", args->sources,
                  "Built-in template name (" + BuiltinList() +
                      ") or JSON file with a template or {\"templates\": [...]}");
  cmd->add_option("--resolution", args->resolution, "Pixels across each clump's largest extent")
      ->check(CLI::Range(16, 20000))
      ->capture_default_str();
  auto* ai = cmd->add_option("--target-ai", args->target_ai,
                             "Angularity index to match (deg; with --target-fe)")
                 ->check(CLI::PositiveNumber);
  auto* fe = cmd->add_option("--target-fe", args->target_fe,
                             "Flat and elongated ratio to match (>= 1; with --target-ai)")
                 ->check(CLI::Range(1.0, 1000.0));
  ai->needs(fe);
  fe->needs(ai);
  cmd->callback([args] { RunMorphology(*args); });
}

}  // namespace interlock::cli
