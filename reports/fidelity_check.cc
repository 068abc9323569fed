#include "reports/fidelity_check.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <numeric>

#include "reports/record_stats.h"
#include "study/lab/metrics/rut_fit.h"

namespace interlock {
namespace {

using report_stats::FindSeries;

// Ranks 1..n, ties sharing their mean rank.
std::vector<double> Ranks(const std::vector<double>& v) {
  std::vector<std::size_t> order(v.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return v[a] < v[b]; });
  std::vector<double> rank(v.size());
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    while (j + 1 < order.size() && v[order[j + 1]] == v[order[i]]) ++j;
    const double mean_rank = 0.5 * static_cast<double>(i + j) + 1.0;
    for (std::size_t k = i; k <= j; ++k) rank[order[k]] = mean_rank;
    i = j + 1;
  }
  return rank;
}

std::size_t ArgMin(const std::vector<double>& v) {
  return static_cast<std::size_t>(std::min_element(v.begin(), v.end()) - v.begin());
}

// One design's curve: the mean over its replicates of the rut at each cycle 1..last, from the
// replicates that recorded every one of them; empty if none did.
std::vector<double> MeanCurve(const EvaluationRecord& e, const std::string& series, int last) {
  std::vector<double> sum(static_cast<std::size_t>(last), 0.0);
  int n = 0;
  for (const ReplicateResult& r : e.replicates) {
    if (r.status != EvaluationStatus::kOk) continue;
    const TimeSeries* s = FindSeries(r, series);
    if (!s) continue;
    std::vector<double> y(static_cast<std::size_t>(last), std::nan(""));
    for (std::size_t i = 0; i < s->x.size(); ++i) {
      const long cycle = std::lround(s->x[i]);
      if (cycle >= 1 && cycle <= last) y[static_cast<std::size_t>(cycle - 1)] = s->y[i];
    }
    if (std::any_of(y.begin(), y.end(), [](double v) { return !std::isfinite(v); })) continue;
    for (std::size_t i = 0; i < y.size(); ++i) sum[i] += y[i];
    ++n;
  }
  if (n == 0) return {};
  for (double& v : sum) v /= n;
  return sum;
}

int LastCycle(const EvaluationRecord& e, const std::string& series) {
  int last = 0;
  for (const ReplicateResult& r : e.replicates) {
    const TimeSeries* s = r.status == EvaluationStatus::kOk ? FindSeries(r, series) : nullptr;
    if (s && !s->x.empty()) last = std::max(last, static_cast<int>(std::lround(s->x.back())));
  }
  return last;
}

}  // namespace

double SpearmanCorrelation(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() != y.size() || x.size() < 3) return std::nan("");
  const std::vector<double> rx = Ranks(x), ry = Ranks(y);
  // Pearson's correlation of the ranks (exact with ties, unlike 1 − 6Σd²/(n(n²−1))).
  const double n = static_cast<double>(x.size());
  const double mx = std::accumulate(rx.begin(), rx.end(), 0.0) / n;
  const double my = std::accumulate(ry.begin(), ry.end(), 0.0) / n;
  double sxy = 0.0, sxx = 0.0, syy = 0.0;
  for (std::size_t i = 0; i < rx.size(); ++i) {
    sxy += (rx[i] - mx) * (ry[i] - my);
    sxx += (rx[i] - mx) * (rx[i] - mx);
    syy += (ry[i] - my) * (ry[i] - my);
  }
  if (sxx == 0.0 || syy == 0.0) return std::nan("");
  return sxy / std::sqrt(sxx * syy);
}

FidelityCheck CheckFidelity(const ResultStore& store, const std::string& series) {
  FidelityCheck check;
  // The last cycle: the longest that at least three designs reached (an optimize study's
  // confirmed designs ran longer than its screening; a sweep's runs all end together).
  std::map<int, int> reached;  // last cycle → designs that ran exactly that far
  for (const EvaluationRecord& e : store.evaluations()) {
    if (e.status == EvaluationStatus::kOk) ++reached[LastCycle(e, series)];
  }
  int designs = 0;
  for (auto it = reached.rbegin(); it != reached.rend(); ++it) {
    designs += it->second;
    if (designs >= 3) {
      check.last_cycle = it->first;
      break;
    }
  }
  if (check.last_cycle < 4) return check;
  std::vector<std::vector<double>> curves;
  for (const EvaluationRecord& e : store.evaluations()) {
    if (e.status != EvaluationStatus::kOk) continue;
    std::vector<double> curve = MeanCurve(e, series, check.last_cycle);
    if (curve.empty()) continue;
    check.evaluations.push_back(e.index);
    curves.push_back(std::move(curve));
  }
  if (curves.size() < 3) return check;
  std::vector<double> final_rut;
  for (const auto& c : curves) final_rut.push_back(c.back());
  std::vector<double> cycles(static_cast<std::size_t>(check.last_cycle));
  std::iota(cycles.begin(), cycles.end(), 1.0);
  for (int k : {3, 5, 10, 20, 30, 50, 100, 200, 300}) {
    if (k >= check.last_cycle) break;
    FidelityRanking r;
    r.cycles = k;
    std::vector<double> at_k, extrapolated;
    for (const auto& c : curves) {
      at_k.push_back(c[static_cast<std::size_t>(k - 1)]);
      const cyclic::RutFit fit = cyclic::FitPowerLaw(
          std::span<const double>(cycles.data(), static_cast<std::size_t>(k)),
          std::span<const double>(c.data(), static_cast<std::size_t>(k)));
      extrapolated.push_back(fit.ok ? fit.Predict(check.last_cycle) : std::nan(""));
    }
    r.spearman_rut = SpearmanCorrelation(at_k, final_rut);
    r.same_best_rut = ArgMin(at_k) == ArgMin(final_rut);
    const bool all_fitted = std::all_of(extrapolated.begin(), extrapolated.end(),
                                        [](double v) { return std::isfinite(v); });
    r.spearman_extrapolated = all_fitted ? SpearmanCorrelation(extrapolated, final_rut) : std::nan("");
    r.same_best_extrapolated = all_fitted && ArgMin(extrapolated) == ArgMin(final_rut);
    check.rankings.push_back(r);
  }
  return check;
}

void WriteFidelityCheck(const ResultStore& store, const StudySpec& spec,
                        const std::string& directory, ReportFiles& files) {
  const FidelityCheck check = CheckFidelity(store);
  if (check.rankings.empty()) return;
  const std::string path = directory + "/fidelity.md";
  std::ofstream md(path);
  if (!md) throw StoreError("cannot write '" + path + "'");
  md << fmt::format(
      "# Short runs against long ones: {} ({} geogrid)\n\n"
      "Does the rut after k cycles rank the designs as the rut after {} cycles does? {} designs "
      "(evaluations {}), each the mean over its replicates. Spearman's rank correlation ρ (1: the "
      "same order); \"same best\": the design with the least rut after k cycles (or the least "
      "power-law extrapolation of cycles 1..k) is the one with the least rut at the end. An "
      "optimization screening with k cycles can only be as good as this ranking.\n\n"
      "| k [cycles] | ρ, rut after k | same best | ρ, power law of 1..k at {} | same best |\n"
      "|---|---|---|---|---|\n",
      store.study_name(), report_stats::Product(store, spec), check.last_cycle, check.evaluations.size(),
      fmt::join(check.evaluations, ", "), check.last_cycle);
  const auto rho = [](double v) { return std::isfinite(v) ? fmt::format("{:.2f}", v) : "-"; };
  for (const FidelityRanking& r : check.rankings) {
    md << fmt::format("| {} | {} | {} | {} | {} |\n", r.cycles, rho(r.spearman_rut),
                      r.same_best_rut ? "yes" : "no", rho(r.spearman_extrapolated),
                      r.same_best_extrapolated ? "yes" : "no");
  }
  files.files.push_back(path);
}

}  // namespace interlock
