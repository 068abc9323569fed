// Small helpers the report tables share: a metric's mean and standard error over an
// evaluation's replicates, millimetre and percent text, and a test option's value at an
// evaluation (from the options the store recorded for it, defaults filled in).
#pragma once

#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "study/config/study_spec.h"
#include "study/store/evaluation_record.h"
#include "study/store/result_store.h"

namespace interlock::report_stats {

struct Stat {
  double mean = std::nan("");
  double std_error = std::nan("");  // standard error of the mean (0 for one replicate)
  int n = 0;                        // replicates that reported the metric
};

// Over the replicates that succeeded and reported a finite value.
Stat Of(const EvaluationRecord& e, const std::string& metric);

// Every metric name any replicate of the store reported, in name order.
std::vector<std::string> MetricNames(const ResultStore& store);

// A metric's CSV column name: the name with its unit appended ("rut" in "m" -> "rut_m",
// "plate_pressure" in "Pa" -> "plate_pressure_Pa", "rut_slope_late" in "m/cycle" ->
// "rut_slope_late_m_per_cycle", "N·m^2" -> "_N_m2"); the bare name for a ratio (unit "1") or
// a metric without a unit ("").
std::string MetricColumn(const std::string& metric, const std::string& unit);

// `name` made unique among `used` (and added to it): unchanged when free, else with "_" + `kind`
// appended ("objective" of a metric -> "objective_metric"), then "_" until free.
std::string UniqueColumn(const std::string& name, const std::string& kind,
                         std::set<std::string>& used);

// How a person reads a metric in a plot or table: its unit with the factor from SI. Lengths in
// mm ("m" -> "mm", "m/cycle" -> "mm/cycle", a factor of 1000), pressures in kPa, a ratio ("1")
// or a count ("") without a unit, anything else as the test declares it.
struct ShownUnit {
  std::string unit;     // "" : none
  double factor = 1.0;  // shown = factor × SI value
  // "rut [mm]", "value" (no unit).
  std::string Label(const std::string& name) const { return unit.empty() ? name : name + " [" + unit + "]"; }
};
ShownUnit ShownUnitOf(const std::string& si_unit);
// The unit of `metric` as `spec`'s test declares it (MetricInfos), "" when unknown.
std::string MetricUnit(const StudySpec& spec, const std::string& metric);

// "14.2 ± 0.4" (metres shown in millimetres), "-" when missing.
std::string Mm(const Stat& s);
// "33 ± 4" (a fraction shown in percent), "-" when missing.
std::string Percent(const Stat& s);

// Test option `pointer` (below the parameters: "/fines_mass_fraction", "/geogrid/product") at
// evaluation e, as its runs used it: from the record's resolved options (every default filled
// in by the test, EvaluationRecord::resolved_parameters). A record of a store written before
// they were kept falls back to what the study gave: the design variable at that path (a
// categorical one's choice), else the config's parameters. Null when neither says: a report
// shows "-" then, never a default of its own.
nlohmann::json Option(const StudySpec& spec, const EvaluationRecord& e, const std::string& pointer);
// The same as a number; NaN when unknown or not a number.
double Number(const StudySpec& spec, const EvaluationRecord& e, const std::string& pointer);
// The same as text ("" when unknown or not a string).
std::string Text(const StudySpec& spec, const EvaluationRecord& e, const std::string& pointer);

// The replicate's time series called `name`, or nullptr.
const TimeSeries* FindSeries(const ReplicateResult& r, const std::string& name);

// The geogrid product of a cyclic study: the first evaluation's /geogrid/product that says
// one, "" when none does.
std::string Product(const ResultStore& store, const StudySpec& spec);

}  // namespace interlock::report_stats
