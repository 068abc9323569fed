// The surrogate of a gp_ei optimize study in its report (DIR/report/surrogate.md,
// surrogate.csv and one surrogate_slices_VARIABLE.svg per design variable):
//  - the model's predicted mean and its ±2 sd band along each design variable through the
//    recommended design (one-dimensional slices: the other variables held at that design);
//  - the predicted optimum (the evaluated design with the lowest posterior mean, what the
//    search recommends and the confirmation stage confirms first) with its uncertainty;
//  - the prediction at every confirmed and reference design against what was measured there.
//
// The model is rebuilt from the store, not stored: ReplaySurrogateSearch
// (study/runner/surrogate_stage.h) runs the stage's own ask/tell loop with the store's records
// answering every point, so the report's model is the search's last one bit for bit — the same
// code, options and seeds, the same evaluations in the same order — with no second
// implementation of the fit and no hyperparameters in the store's format to keep in step. Its
// cost is the search's own model fitting again (the study's runs are not repeated): well under
// a second per round for the few dozen evaluations a DEM study affords.
//
// Units: the objective in its metric's unit, a metric in metres (a rut) in millimetres; each
// variable in the unit of the test option it sets (the test's OptionSet), in the CSV in SI.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "reports/tables.h"
#include "study/config/study_spec.h"
#include "study/store/result_store.h"

namespace interlock {

// The model along one variable through the recommended design, in the objective's SI unit and
// sense (a maximized objective is shown as itself, not negated).
struct SurrogateSlice {
  std::string variable;
  std::vector<double> x;     // the variable, lower to upper bound
  std::vector<double> mean;  // posterior mean there
  std::vector<double> sd;    // posterior standard deviation of the mean there (no noise)
};

// A confirmed or reference design: the screening model's prediction and the measurement.
struct SurrogateCheck {
  std::int64_t index = -1;  // the confirmation-stage record
  std::string phase;        // "confirm" or "reference"
  std::vector<double> point;
  double predicted_mean = 0.0, predicted_sd = 0.0;
  double measured_mean = 0.0, measured_se = 0.0;  // objective and its standard error
  bool ok = false;                                // the confirmation run succeeded
};

struct SurrogateView {
  std::string note;       // why there is no model ("" when there is one)
  int evaluations = 0;    // screening evaluations the model was fitted to
  bool complete = true;   // false: the search had not finished
  std::int64_t recommended_index = -1;  // the recommended design's screening record
  std::vector<double> recommended;
  double predicted_mean = 0.0, predicted_sd = 0.0;  // there
  double noise_sd = 0.0;                 // the nugget's standard deviation
  std::vector<double> length_scales;     // per variable, in its units
  std::vector<SurrogateSlice> slices;    // one per variable
  std::vector<SurrogateCheck> checks;    // the confirmation stage's designs, in store order
};

// The model of a gp_ei optimize study (empty with a note for any other study, or when it cannot
// be rebuilt), sliced at `slice_points` (>= 2) points per variable.
SurrogateView SurrogateOfStudy(const ResultStore& store, const StudySpec& spec,
                               int slice_points = 101);

// Writes surrogate.md, surrogate.csv and the slices when the study's search is gp_ei; lists them
// in `files`. Throws StoreError when a file cannot be written.
void WriteSurrogateReport(const ResultStore& store, const StudySpec& spec,
                          const std::string& directory, ReportFiles& files);

}  // namespace interlock
