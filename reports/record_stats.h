// Small helpers the report tables share: a metric's mean and standard error over an
// evaluation's replicates, millimetre and percent text, and a test parameter's value at an
// evaluation (a design variable's, else the config's).
#pragma once

#include <cmath>
#include <string>

#include "study/config/study_spec.h"
#include "study/store/evaluation_record.h"

namespace interlock::report_stats {

struct Stat {
  double mean = std::nan("");
  double std_error = std::nan("");  // standard error of the mean (0 for one replicate)
  int n = 0;                        // replicates that reported the metric
};

// Over the replicates that succeeded and reported a finite value.
Stat Of(const EvaluationRecord& e, const std::string& metric);

// "14.2 ± 0.4" (metres shown in millimetres), "-" when missing.
std::string Mm(const Stat& s);
// "33 ± 4" (a fraction shown in percent), "-" when missing.
std::string Percent(const Stat& s);

// Test parameter `name` at evaluation e: a design variable's value (a categorical one's label
// read as a number), else /test/parameters/name, else `fallback`.
double Parameter(const StudySpec& spec, const EvaluationRecord& e, const std::string& name,
                 double fallback);

// The replicate's time series called `name`, or nullptr.
const TimeSeries* FindSeries(const ReplicateResult& r, const std::string& name);

// The geogrid product of a cyclic study ("TX190L" unless the config names another).
std::string Product(const StudySpec& spec);

}  // namespace interlock::report_stats
