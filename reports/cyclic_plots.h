// The cyclic plate study's own plots (SVG and PNG beside the tables), from the result store:
//  - rut_vs_cycles.svg: the best design's and each reference's rut against the cycle (then the
//    next best screened ones, at most 6 cases), with the geogrid (solid) and without (dashed),
//    the replicates as a band of mean ± standard error, each curve named by what it is (the
//    reference's name, or the design's variables with their names), the thesis's 500-cycle
//    ruts only where the curves reach near 500 cycles;
//  - porosity_profile.svg: porosity against height in the best design's layer before and after
//    loading, the geogrid's nominal level marked, the top slab (the one the rough surface cuts,
//    partly filled) left out;
//  - renders (PNG): the last frame of each of this study's runs that exported frames
//    (DIR/specimens/frames-KEY-seedS-CASE.h5, KEY from the run's options: frames of other
//    studies sharing the specimen cache are left out), titled by evaluation, seed and cycle.
#pragma once

#include <string>
#include <vector>

#include "reports/tables.h"
#include "study/config/study_spec.h"

namespace interlock {

// A curve over an evaluation's replicates: at each x (the first replicate's, up to the shortest
// replicate) the mean and mean ± standard error of the y values, each times `factor`.
struct ReplicateBand {
  std::vector<double> x, mean, lo, hi;
  int replicates = 0;
};
ReplicateBand BandOf(const EvaluationRecord& e, const std::string& series, double factor);

// The curve's name in a legend: the reference's name ("BM70"), else "best: " / "" and the
// design's variables with their names.
std::string CaseLabel(const StudySpec& spec, const EvaluationRecord& e, bool best);

// The key the cyclic test names a run's frame files by (cyclic_plate.cc: the first 12 hex
// digits of the SHA-256 of its resolved options), from a record's resolved_parameters; "" when
// the record has none.
std::string FrameRunKey(const EvaluationRecord& e);

void WriteCyclicPlots(const ResultStore& store, const StudySpec& spec, const std::string& directory,
                      ReportFiles& files);

}  // namespace interlock
