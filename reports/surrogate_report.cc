#include "reports/surrogate_report.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <exception>
#include <fstream>
#include <memory>
#include <utility>

#include "optimizers/surrogate_search.h"
#include "reports/plots/chart.h"
#include "study/protocols/registry.h"
#include "study/runner/study_design.h"
#include "study/runner/surrogate_stage.h"
#include "study/virtual_test/option_set.h"

namespace interlock {
namespace {

namespace opt = interlock::optimizers;

template <typename... Args>
void Add(std::string& text, fmt::format_string<Args...> format, Args&&... args) {
  text += fmt::format(format, std::forward<Args>(args)...);
}

// How a quantity in `si_unit` is shown: metres (a rut) as millimetres, the rest as they are.
struct Shown {
  double scale = 1.0;
  std::string unit;
  std::string Label(const std::string& name) const {
    return unit.empty() || unit == "1" ? name : fmt::format("{} [{}]", name, unit);
  }
};
Shown ShownUnit(const std::string& si_unit) {
  if (si_unit == "m") return {1e3, "mm"};
  return {1.0, si_unit};
}

std::string MetricUnit(const VirtualTest* test, const std::string& metric) {
  if (!test) return "";
  for (const MetricInfo& info : test->MetricInfos()) {
    if (info.name == metric) return info.unit;
  }
  return "";
}

// The unit of the test option a variable sets ("" when the test does not declare it).
std::string VariableUnit(const VirtualTest* test, const VariableSpec& v) {
  const std::string prefix = "/test/parameters";
  if (!test || !test->option_set() || !v.path.starts_with(prefix)) return "";
  const OptionInfo* info = test->option_set()->Find(v.path.substr(prefix.size()));
  return info ? info->unit : "";
}

// A file name part from a variable name: letters, digits, '_' and '-' kept, the rest '_'.
std::string FileToken(const std::string& name) {
  std::string token = name;
  for (char& c : token) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-') c = '_';
  }
  return token;
}

opt::GpPrediction PredictAt(const opt::SurrogateSearch& search, const opt::GaussianProcess& model,
                            const std::vector<double>& x) {
  std::vector<double> u = search.space().ToUnit(search.space().Clip(x));
  for (double& c : u) c = std::clamp(c, 0.0, 1.0);
  return model.Predict(u);
}

}  // namespace

SurrogateView SurrogateOfStudy(const ResultStore& store, const StudySpec& spec,
                               int slice_points) {
  SurrogateView view;
  if (spec.kind != StudyKind::kOptimize || !UsesSurrogateSearch(spec.search)) {
    view.note = "the study's search is not gp_ei";
    return view;
  }
  const std::unique_ptr<VirtualTest> test = MakeVirtualTest(spec.test.name);
  if (!test) {
    view.note = "the study's test \"" + spec.test.name + "\" is unknown to this build";
    return view;
  }
  const bool maximize = spec.objective && spec.objective->sense == ObjectiveSense::kMaximize;
  const double sign = maximize ? -1.0 : 1.0;  // the model is of the minimized value
  try {
    const PrerunConstraints prerun(spec, *test);
    const SurrogateReplay replay = ReplaySurrogateSearch(spec, prerun, store);
    const opt::SurrogateSearch& search = replay.search;
    if (search.evaluations() == 0) {
      view.note = "no screening evaluation has finished";
      return view;
    }
    view.evaluations = search.evaluations();
    view.complete = replay.complete;
    const opt::GaussianProcess model = search.FitModel();
    const std::vector<std::int64_t> ranked = RankByPosteriorMean(replay, store);
    if (ranked.empty()) {
      view.note = "no screening evaluation succeeded";
      return view;
    }
    // The recommendation among the designs that ran (as the stage names its best).
    const EvaluationRecord& best = store.evaluations().at(static_cast<std::size_t>(ranked[0]));
    view.recommended_index = best.index;
    view.recommended = best.point;
    const opt::GpPrediction at_best = PredictAt(search, model, best.point);
    view.predicted_mean = sign * at_best.mean;
    view.predicted_sd = std::sqrt(at_best.variance);
    view.noise_sd = std::sqrt(model.noise_variance());
    const std::size_t d = spec.design.variables.size();
    for (std::size_t i = 0; i < d; ++i) {
      const VariableSpec& v = spec.design.variables[i];
      view.length_scales.push_back((v.upper - v.lower) *
                                   std::exp(model.hyperparameters().log_length_scales.at(i)));
      SurrogateSlice slice;
      slice.variable = v.name;
      for (int k = 0; k < slice_points; ++k) {
        std::vector<double> x = best.point;
        x[i] = v.lower + (v.upper - v.lower) * k / (slice_points - 1);
        const opt::GpPrediction p = PredictAt(search, model, x);
        slice.x.push_back(x[i]);
        slice.mean.push_back(sign * p.mean);
        slice.sd.push_back(std::sqrt(p.variance));
      }
      view.slices.push_back(std::move(slice));
    }
    for (const EvaluationRecord& r : store.evaluations()) {
      if (!IsConfirmationPhase(r.phase)) continue;
      const opt::GpPrediction p = PredictAt(search, model, r.point);
      view.checks.push_back({r.index, r.phase, r.point, sign * p.mean, std::sqrt(p.variance),
                             r.objective, r.std_error, r.status == EvaluationStatus::kOk});
    }
  } catch (const std::exception& e) {
    view = SurrogateView{};
    view.note = std::string("the model could not be rebuilt from the store: ") + e.what();
  }
  return view;
}

namespace {

void WriteSlices(const StudySpec& spec, const SurrogateView& view, const VirtualTest* test,
                 const std::string& directory, ReportFiles& files) {
  const std::string metric = spec.objective ? spec.objective->metric : "objective";
  const Shown y = ShownUnit(MetricUnit(test, metric));
  for (std::size_t i = 0; i < view.slices.size(); ++i) {
    const SurrogateSlice& s = view.slices[i];
    const VariableSpec& v = spec.design.variables[i];
    const Shown x = ShownUnit(VariableUnit(test, v));
    auto scaled = [](const std::vector<double>& values, double scale) {
      std::vector<double> out;
      for (double value : values) out.push_back(scale * value);
      return out;
    };
    std::vector<double> lower, upper;
    for (std::size_t k = 0; k < s.x.size(); ++k) {
      lower.push_back(y.scale * (s.mean[k] - 2.0 * s.sd[k]));
      upper.push_back(y.scale * (s.mean[k] + 2.0 * s.sd[k]));
    }
    plots::Chart chart;
    chart.title = fmt::format("Surrogate along {} through the recommended design (evaluation {})",
                              v.name, view.recommended_index);
    chart.x_label = x.Label(v.name);
    chart.y_label = y.Label(metric + " (predicted)");
    const std::vector<double> xs = scaled(s.x, x.scale);
    chart.series.push_back({"posterior mean", xs, scaled(s.mean, y.scale), plots::PaletteColor(0)});
    plots::Series band_low{"mean ± 2 sd", xs, lower, plots::PaletteColor(0)};
    band_low.dashed = true;
    band_low.width = 1.0;
    plots::Series band_high{"", xs, upper, plots::PaletteColor(0)};
    band_high.dashed = true;
    band_high.width = 1.0;
    chart.series.push_back(band_low);
    chart.series.push_back(band_high);
    plots::Series rec{"recommended design", {x.scale * view.recommended[i]},
                      {y.scale * view.predicted_mean}, plots::PaletteColor(1)};
    rec.line = false;
    rec.markers = true;
    chart.series.push_back(rec);
    WriteChartFile(chart, directory + "/surrogate_slices_" + FileToken(v.name) + ".svg", files);
  }
}

void WriteSlicesCsv(const StudySpec& spec, const SurrogateView& view, const std::string& path,
                    const std::string& y_unit, ReportFiles& files) {
  std::ofstream csv(path);
  const std::string u = y_unit.empty() ? "" : "_" + y_unit;
  csv << "variable,value,predicted_mean" << u << ",predicted_sd" << u << ",lower_2sd" << u
      << ",upper_2sd" << u << "\n";
  for (std::size_t i = 0; i < view.slices.size(); ++i) {
    const SurrogateSlice& s = view.slices[i];
    for (std::size_t k = 0; k < s.x.size(); ++k) {
      csv << fmt::format("{},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g}\n",
                         spec.design.variables[i].name, s.x[k], s.mean[k], s.sd[k],
                         s.mean[k] - 2.0 * s.sd[k], s.mean[k] + 2.0 * s.sd[k]);
    }
  }
  if (!csv) throw StoreError("cannot write " + path);
  files.files.push_back(path);
}

std::string PointText(const StudySpec& spec, const std::vector<double>& point) {
  std::string text;
  for (std::size_t i = 0; i < point.size() && i < spec.design.variables.size(); ++i) {
    text += fmt::format("{}{} = {:.4g}", i ? ", " : "", spec.design.variables[i].name, point[i]);
  }
  return text;
}

std::string MarkdownOf(const StudySpec& spec, const SurrogateView& view, const VirtualTest* test) {
  const std::string metric = spec.objective ? spec.objective->metric : "objective";
  const Shown y = ShownUnit(MetricUnit(test, metric));
  const std::string unit = y.unit.empty() || y.unit == "1" ? "" : " " + y.unit;
  std::string md = "# Surrogate model (gp_ei)\n\n";
  if (!view.note.empty()) {
    Add(md, "No model: {}.\n", view.note);
    return md;
  }
  if (!view.complete) Add(md, "**The search had not finished: the model of what had.**\n\n");
  Add(md, "The Gaussian process of the search (Matérn-5/2, a nugget for the noise, maximum-"
      "likelihood hyperparameters: optimizers/gaussian_process.h), rebuilt from the store by "
      "replaying the search: the model of its last round, fitted to the {} screening evaluations "
      "of {}. Fitted noise sd {:.4g}{}; length scales: ",
      view.evaluations, metric, y.scale * view.noise_sd, unit);
  for (std::size_t i = 0; i < view.length_scales.size(); ++i) {
    const VariableSpec& v = spec.design.variables[i];
    const std::string vu = VariableUnit(test, v);
    Add(md, "{}{} {:.3g}{}", i ? ", " : "", v.name, view.length_scales[i],
        vu.empty() || vu == "1" ? "" : " " + vu);
  }
  Add(md, " (a length scale beyond the variable's range: the objective is nearly linear along "
      "it).\n\n## Predicted optimum\n\n");
  Add(md, "Evaluation {} ({}), the evaluated design with the lowest posterior mean: {} = "
      "{:.5g} ± {:.2g}{} (posterior mean ± sd of the mean; ±2 sd: [{:.5g}, {:.5g}]). This is "
      "the design the search recommends and the confirmation stage confirms first.\n",
      view.recommended_index, PointText(spec, view.recommended), metric,
      y.scale * view.predicted_mean, y.scale * view.predicted_sd, unit,
      y.scale * (view.predicted_mean - 2.0 * view.predicted_sd),
      y.scale * (view.predicted_mean + 2.0 * view.predicted_sd));
  Add(md, "\n## Slices through the optimum\n\nThe predicted mean and its ±2 sd band along each "
      "variable, the others held at the recommended design (surrogate.csv has the numbers, in "
      "SI units):\n\n");
  for (const SurrogateSlice& s : view.slices) {
    Add(md, "- {}: surrogate_slices_{}.svg\n", s.variable, FileToken(s.variable));
  }
  Add(md, "\n## Prediction at the confirmed designs\n\n");
  if (view.checks.empty()) {
    Add(md, "The study has no confirmation stage.\n");
    return md;
  }
  const std::string confirm_metric = spec.confirm.metric.empty() ? metric : spec.confirm.metric;
  Add(md, "The screening model's prediction of {} against the confirmation's measurement of {} "
      "(its parameters: {}). z = (measured − predicted) / √(sd² + s.e.²); |z| > 2 says the "
      "confirmation fidelity or the model disagrees with the screening beyond their "
      "uncertainty.\n\n",
      metric, confirm_metric, spec.confirm.parameters.dump());
  Add(md, "| evaluation | phase | design | predicted{0} (mean ± sd) | measured{0} (mean ± s.e.) "
      "| z |\n|---|---|---|---|---|---|\n", unit.empty() ? "" : " [" + y.unit + "]");
  for (const SurrogateCheck& c : view.checks) {
    const double se = std::hypot(c.predicted_sd, c.measured_se);
    Add(md, "| {} | {} | {} | {:.5g} ± {:.2g} | {} | {} |\n", c.index, c.phase,
        PointText(spec, c.point), y.scale * c.predicted_mean, y.scale * c.predicted_sd,
        c.ok ? fmt::format("{:.5g} ± {:.2g}", y.scale * c.measured_mean, y.scale * c.measured_se)
             : std::string("failed"),
        c.ok && se > 0.0 ? fmt::format("{:.2f}", (c.measured_mean - c.predicted_mean) / se)
                         : std::string("-"));
  }
  return md;
}

}  // namespace

void WriteSurrogateReport(const ResultStore& store, const StudySpec& spec,
                          const std::string& directory, ReportFiles& files) {
  if (spec.kind != StudyKind::kOptimize || !UsesSurrogateSearch(spec.search)) return;
  const SurrogateView view = SurrogateOfStudy(store, spec);
  const std::unique_ptr<VirtualTest> test = MakeVirtualTest(spec.test.name);
  const std::string md_path = directory + "/surrogate.md";
  std::ofstream md(md_path);
  md << MarkdownOf(spec, view, test.get());
  if (!md) throw StoreError("cannot write " + md_path);
  files.files.push_back(md_path);
  if (!view.note.empty()) return;
  const std::string metric = spec.objective ? spec.objective->metric : "";
  WriteSlicesCsv(spec, view, directory + "/surrogate.csv", MetricUnit(test.get(), metric), files);
  WriteSlices(spec, view, test.get(), directory, files);
}

}  // namespace interlock
