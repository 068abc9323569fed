// The cyclic plate study's report table (DIR/report/cyclic.md and cyclic.csv): for every
// evaluated gradation, the rut of the stabilized case and of its unstabilized twin (mean and
// standard error over the replicates), the geogrid's benefit, the power-law extrapolations, and —
// where the gradation is one of the thesis's — Peralta's (2016, §5.3.3, Figures 5.12-5.13)
// 500-cycle ruts beside them; then what the rut curve says beyond its last value: the rut after
// cycles 1 and 100, its late slope, the elastic rebound and the shakedown range. Read from the
// result store alone, like every report table.
#pragma once

#include <string>

#include "reports/tables.h"
#include "study/config/study_spec.h"

namespace interlock {

// The thesis's result for one of its four cases, or nullptr (TX190L, PSR 2.1, 40 % fines, and
// dmax_over_rib 0.5 or 0.7, to 1e-6).
struct ThesisCyclicResult {
  const char* name;         // "BM50", "BM70"
  double dmax_over_rib;
  double rut_stabilized;    // [m] after 500 cycles
  double rut_unstabilized;  // [m]
};
const ThesisCyclicResult* FindThesisCase(const std::string& product, double dmax_over_rib,
                                         double size_ratio, double fines_mass_fraction);
// The thesis case evaluation e ran, from the options it ran with (report_stats::Option), or
// nullptr.
const ThesisCyclicResult* ThesisCaseOf(const StudySpec& spec, const EvaluationRecord& e);

// The shakedown ranges (study/lab/metrics/shakedown.h) `metric` ("shakedown_range" or
// "shakedown_range_unstabilized") gives e's successful replicates, as their distinct letters
// ("A", "A/C"); "-" when none reported one.
std::string ShakedownLetters(const EvaluationRecord& e,
                             const std::string& metric = "shakedown_range");
// True when a successful replicate of e (the case with the geogrid, or the only one) ended
// beyond range B: incremental collapse (C), a layer still failing at its last cycle.
bool BeyondShakedownB(const EvaluationRecord& e);

// Writes the two files into `directory` and lists them in `files`. Throws StoreError on I/O
// failure.
void WriteCyclicTable(const ResultStore& store, const StudySpec& spec, const std::string& directory,
                      ReportFiles& files);

}  // namespace interlock
