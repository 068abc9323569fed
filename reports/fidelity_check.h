// Does a short run rank gradations as a long one does? The question behind every multi-fidelity
// search (the optimization screens with a few cycles and confirms with 500): if the rut after
// k cycles orders the designs differently from the rut at the end, the screening picks the
// wrong candidates however well it is searched.
//
// For a cyclic plate study whose runs went on past k cycles, each design's rut after k cycles
// (read off its rut curve, mean over replicates), and the power-law fit of its first k cycles
// extrapolated to the last cycle (the short fidelity's extrapolation, cyclic/rut_fit.h), are
// ranked against its rut at the last cycle: Spearman's rank correlation over the designs, and
// whether the design with the least rut is the same. Read from the result store alone
// (report/fidelity.md).
#pragma once

#include <string>
#include <vector>

#include "reports/tables.h"
#include "study/config/study_spec.h"

namespace interlock {

struct FidelityRanking {
  int cycles = 0;                      // k, the short run's length
  double spearman_rut = 0.0;           // rank correlation of rut(k) with rut(last) [-]
  double spearman_extrapolated = 0.0;  // ... of the power law of cycles 1..k at the last cycle
  bool same_best_rut = false;          // the least rut(k) is the least rut(last)
  bool same_best_extrapolated = false;
};

struct FidelityCheck {
  int last_cycle = 0;           // the cycle every compared run reached
  std::vector<std::int64_t> evaluations;  // the designs compared (evaluation indices)
  std::vector<FidelityRanking> rankings;  // one per k < last_cycle, k in 3, 5, 10, 20, 50...
};

// Spearman's rank correlation of x and y (ties get their mean rank); NaN for fewer than 3
// pairs or a constant series.
double SpearmanCorrelation(const std::vector<double>& x, const std::vector<double>& y);

// Over the store's successful evaluations whose every replicate has a `series` curve (default
// the stabilized rut) reaching a common last cycle; empty rankings when fewer than 3 designs do.
FidelityCheck CheckFidelity(const ResultStore& store, const std::string& series = "rut_vs_cycle");

// Writes report/fidelity.md when CheckFidelity finds something to rank.
void WriteFidelityCheck(const ResultStore& store, const StudySpec& spec,
                        const std::string& directory, ReportFiles& files);

}  // namespace interlock
