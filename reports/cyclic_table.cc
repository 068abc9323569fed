#include "reports/cyclic_table.h"

#include "reports/extrapolation.h"
#include "reports/record_stats.h"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <set>
#include <vector>

#include "study/lab/metrics/shakedown.h"

namespace interlock {
namespace {

using report_stats::Mm;
using report_stats::Of;
using report_stats::Number;
using report_stats::Percent;
using report_stats::Product;
using report_stats::Stat;

// Peralta (2016) §5.3.3: "a final surface deformation equal to 14.2 mm, while the
// non-stabilized one exhibited ... 21.2 mm" (BM50, Figure 5.12); "19.2 mm ... 18.2 mm" (BM70,
// Figure 5.13). TX190L, PSR 2.1, 40 % fines by mass, 500 cycles.
constexpr ThesisCyclicResult kThesis[] = {
    {"BM50", 0.5, 14.2e-3, 21.2e-3},
    {"BM70", 0.7, 19.2e-3, 18.2e-3},
};

// A porosity (or any fraction) to three places, ± its standard error over replicates.
std::string Fraction(const Stat& s) {
  if (!std::isfinite(s.mean)) return "-";
  if (s.n > 1) return fmt::format("{:.3f} ± {:.3f}", s.mean, s.std_error);
  return fmt::format("{:.3f}", s.mean);
}

// An option's value to three figures, "-" when the store does not say.
std::string Figure(double x) { return std::isfinite(x) ? fmt::format("{:.3g}", x) : "-"; }

// A small length in millimetres (or a rate in mm per cycle) to three figures, ± its standard
// error over replicates; "-" when missing.
std::string SmallMm(const Stat& s) {
  if (!std::isfinite(s.mean)) return "-";
  if (s.n > 1) return fmt::format("{:.3g} ± {:.2g}", 1e3 * s.mean, 1e3 * s.std_error);
  return fmt::format("{:.3g}", 1e3 * s.mean);
}

std::string Csv(double x) { return std::isfinite(x) ? fmt::format("{:.17g}", x) : ""; }

}  // namespace

std::string ShakedownLetters(const EvaluationRecord& e, const std::string& metric) {
  std::set<int> ranges;
  for (const ReplicateResult& r : e.replicates) {
    if (r.status != EvaluationStatus::kOk) continue;
    const auto it = r.metrics.find(metric);
    if (it != r.metrics.end() && std::isfinite(it->second)) {
      ranges.insert(static_cast<int>(std::lround(it->second)));
    }
  }
  std::string letters;
  for (int range : ranges) {
    letters += (letters.empty() ? "" : "/") + std::string(cyclic::ShakedownRangeLetter(range));
  }
  return letters.empty() ? "-" : letters;
}

bool BeyondShakedownB(const EvaluationRecord& e) {
  for (const ReplicateResult& r : e.replicates) {
    if (r.status != EvaluationStatus::kOk) continue;
    const auto it = r.metrics.find("shakedown_range");
    if (it != r.metrics.end() && it->second > 2.5) return true;
  }
  return false;
}

const ThesisCyclicResult* FindThesisCase(const std::string& product, double dmax_over_rib,
                                         double size_ratio, double fines_mass_fraction) {
  // Written so that an unknown (NaN) figure matches no case.
  if (product != "TX190L" || !(std::abs(size_ratio - 2.1) <= 1e-6) ||
      !(std::abs(fines_mass_fraction - 0.4) <= 1e-6)) {
    return nullptr;
  }
  for (const ThesisCyclicResult& t : kThesis) {
    if (std::abs(dmax_over_rib - t.dmax_over_rib) < 1e-6) return &t;
  }
  return nullptr;
}

const ThesisCyclicResult* ThesisCaseOf(const StudySpec& spec, const EvaluationRecord& e) {
  return FindThesisCase(report_stats::Text(spec, e, "/geogrid/product"),
                        Number(spec, e, "/dmax_over_rib"), Number(spec, e, "/size_ratio"),
                        Number(spec, e, "/fines_mass_fraction"));
}

void WriteCyclicTable(const ResultStore& store, const StudySpec& spec, const std::string& directory,
                      ReportFiles& files) {
  const std::string md_path = directory + "/cyclic.md";
  const std::string csv_path = directory + "/cyclic.csv";
  std::ofstream md(md_path), csv(csv_path);
  if (!md || !csv) throw StoreError("cannot write '" + md_path + "' or '" + csv_path + "'");
  const std::string product = Product(store, spec);
  md << fmt::format(
      "# Cyclic plate load test: {} ({} geogrid)\n\n"
      "Rut = drop of the plate centre below its height at first contact, read when the plate's "
      "contact force reaches the stop force; mean ± standard error over the replicates; benefit = "
      "1 − rut / rut without geogrid. \"extrap.\" = power-law fit a·N^b of the run's rut curve "
      "evaluated at the extrapolation cycle. Porosity: of the prepared layer, before loading. "
      "Thesis: Peralta (2016) §5.3.3, 500 cycles. rut(1), rut(100): after cycles 1 and 100; late "
      "slope: least-squares slope of the rut from cycle 100 on (the last half of the cycles in "
      "runs under 200); rebound: mean plate rise on unloading over the last 10 cycles; range: "
      "Werkmeister et al.'s (2001) shakedown range A/B/C of the late permanent strain rate, as "
      "adapted to a short test in study/lab/metrics/shakedown.h (one letter per range the "
      "replicates fell in).\n\n"
      "| case | Dmax/rib | Dmax [mm] | PSR | fines | porosity | porosity, no geogrid | cycles | "
      "replicates | rut [mm] | rut, no geogrid [mm] | benefit [%] | rut extrap. [mm] | no geogrid "
      "extrap. [mm] | benefit extrap. [%] | thesis rut [mm] | thesis no geogrid [mm] | thesis "
      "benefit [%] | rut(1) [mm] | rut(100) [mm] | late slope [mm/cycle] | rebound [mm] | range "
      "|\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
      "\n",
      store.study_name(), product);
  // Columns in SI units, the unit in the name (as evaluations.csv and optimization.csv).
  csv << "evaluation,case,dmax_over_rib,coarse_diameter_m,size_ratio,fines_mass_fraction,cycles,"
         "replicates,rut_m,rut_se_m,rut_unstabilized_m,rut_unstabilized_se_m,geogrid_benefit,"
         "rut_power_extrapolated_m,rut_unstabilized_power_extrapolated_m,"
         "geogrid_benefit_extrapolated,thesis_rut_m,thesis_rut_unstabilized_m,layer_porosity,"
         "layer_porosity_unstabilized,rut_cycle_1_m,rut_cycle_100_m,rut_slope_late_m_per_cycle,"
         "resilient_rebound_m,shakedown_range\n";
  bool any_withheld = false;
  for (const EvaluationRecord& e : store.evaluations()) {
    // What each evaluation ran with, from its resolved options (no default repeated here).
    const double dmax_over_rib = Number(spec, e, "/dmax_over_rib");
    const double size_ratio = Number(spec, e, "/size_ratio");
    const double fines = Number(spec, e, "/fines_mass_fraction");
    const ThesisCyclicResult* thesis = ThesisCaseOf(spec, e);
    const Stat rut = Of(e, "rut"), bare = Of(e, "rut_unstabilized");
    const Stat benefit = Of(e, "geogrid_benefit"), cycles = Of(e, "cycles_run");
    const Stat dmax = Of(e, "coarse_diameter");
    const Stat porosity = Of(e, "layer_porosity");
    const Stat bare_porosity = Of(e, "layer_porosity_unstabilized");
    const Stat rut_x = Of(e, "rut_power_extrapolated");
    const Stat bare_x = Of(e, "rut_unstabilized_power_extrapolated");
    const Stat benefit_x = Of(e, "geogrid_benefit_extrapolated");
    // An extrapolation shown only where its fit holds (reports/extrapolation.h); the CSV keeps
    // the figure.
    const double thickness = Number(spec, e, "/layer_thickness");
    const bool rut_x_shown = ExtrapolationShown(rut_x.mean, Of(e, "rut_power_r2").mean, thickness);
    const bool bare_x_shown =
        ExtrapolationShown(bare_x.mean, Of(e, "rut_unstabilized_power_r2").mean, thickness);
    const auto withheld = [&](const Stat& s, bool shown, bool percent) {
      if (!std::isfinite(s.mean)) return std::string("-");
      if (!shown) {
        any_withheld = true;
        return std::string("—¹");
      }
      return percent ? Percent(s) : Mm(s);
    };
    const std::string name = thesis ? thesis->name : fmt::format("#{}", e.index);
    std::string t_rut = "-", t_bare = "-", t_benefit = "-";
    if (thesis) {
      t_rut = fmt::format("{:.1f}", 1e3 * thesis->rut_stabilized);
      t_bare = fmt::format("{:.1f}", 1e3 * thesis->rut_unstabilized);
      t_benefit = fmt::format("{:.0f}", 100 * (1.0 - thesis->rut_stabilized / thesis->rut_unstabilized));
    }
    const Stat rut_1 = Of(e, "rut_cycle_1"), rut_100 = Of(e, "rut_cycle_100");
    const Stat slope = Of(e, "rut_slope_late"), rebound = Of(e, "resilient_rebound");
    const std::string range = ShakedownLetters(e);
    md << fmt::format("| {} | {} | {:.1f} | {} | {} | {} | {} | {:.0f} | {} | {} | {} | "
                      "{} | {} | {} | {} | {} | {} | {} |",
                      name, Figure(dmax_over_rib), 1e3 * dmax.mean, Figure(size_ratio),
                      Figure(fines), Fraction(porosity),
                      Fraction(bare_porosity), cycles.mean, rut.n,
                      Mm(rut), Mm(bare), Percent(benefit), withheld(rut_x, rut_x_shown, false),
                      withheld(bare_x, bare_x_shown, false),
                      withheld(benefit_x, rut_x_shown && bare_x_shown, true), t_rut, t_bare,
                      t_benefit);
    md << fmt::format(" {} | {} | {} | {} | {} |\n", Mm(rut_1), Mm(rut_100), SmallMm(slope),
                      SmallMm(rebound), range);
    csv << fmt::format("{},{},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{},{:.17g},{:.17g},{:.17g},"
                       "{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{},{},{:.17g},{:.17g}",
                       e.index, name, dmax_over_rib, dmax.mean, size_ratio, fines, cycles.mean,
                       rut.n, rut.mean, rut.std_error, bare.mean, bare.std_error, benefit.mean,
                       rut_x.mean, bare_x.mean, benefit_x.mean,
                       thesis ? fmt::format("{:.17g}", thesis->rut_stabilized) : "",
                       thesis ? fmt::format("{:.17g}", thesis->rut_unstabilized) : "",
                       porosity.mean, bare_porosity.mean);
    csv << fmt::format(",{},{},{},{},{}\n", Csv(rut_1.mean), Csv(rut_100.mean), Csv(slope.mean),
                       Csv(rebound.mean), range == "-" ? "" : range);
  }
  if (any_withheld) md << fmt::format("\n¹ {}; the figure is in cyclic.csv.\n", kExtrapolationFootnote);
  md.close();
  csv.close();
  if (!md || !csv) throw StoreError("writing '" + md_path + "' failed (disk full?)");
  files.files.push_back(md_path);
  files.files.push_back(csv_path);
}

}  // namespace interlock
