// Charts drawn with Cairo (a Debian package, libcairo2-dev): one drawing code writes SVG here,
// and PNG or PDF through the same calls if a caller wants them. Line and scatter charts with
// labelled axes and a legend, and a pairwise scatter matrix coloured by a value — what the
// study reports need (rut against cycles, convergence, design points), nothing more.
//
// Why Cairo rather than a hand-written SVG emitter: text metrics (labels are measured before
// they are placed), anti-aliased output in several formats from one path, and a library every
// Linux desktop already carries.
#pragma once

#include <cmath>
#include <string>
#include <utility>
#include <vector>

namespace interlock::plots {

struct Rgb {
  double r = 0.0, g = 0.0, b = 0.0;
};

struct Series {
  Series() = default;
  Series(std::string label_, std::vector<double> x_, std::vector<double> y_, Rgb color_,
         bool line_ = true, bool markers_ = false, bool dashed_ = false)
      : label(std::move(label_)), x(std::move(x_)), y(std::move(y_)), color(color_), line(line_),
        markers(markers_), dashed(dashed_) {}

  std::string label;   // legend entry ("" : none)
  std::vector<double> x, y;
  Rgb color;
  bool line = true;      // join the points
  bool markers = false;  // draw a dot at each point
  bool dashed = false;
  double width = 1.5;    // line width [px]
  // A shaded band between band_lo and band_hi at each x (the replicates' spread: mean ± s.e.
  // or min–max); empty: none. Drawn under the lines, in the series' colour, translucent.
  std::vector<double> band_lo, band_hi;
  bool hollow = false;   // markers drawn as rings (e.g. a failed or skipped evaluation)
  bool cross = false;    // markers drawn as crosses instead of dots
};

// A vertical line across the plot at x (a geogrid's aperture, the layer's top), labelled at
// its top.
struct VerticalLine {
  double x = 0.0;
  std::string label;
  Rgb color{0.4, 0.4, 0.4};
  bool dashed = true;
};

// A text placed at a data point (a confirmation evaluation's name beside its marker).
struct PointLabel {
  double x = 0.0, y = 0.0;
  std::string text;
};

struct Chart {
  std::string title;
  std::string x_label;  // with its unit: "cycle", "rut [mm]"
  std::string y_label;
  std::vector<Series> series;
  double width = 820.0, height = 460.0;  // [px]
  bool y_from_zero = false;              // include 0 in the y range
  bool x_log = false;                    // logarithmic x axis (decades; x must be > 0)
  // Fixed y range (both finite: used as is, no "nice" widening); NaN: from the data.
  double y_min = std::nan(""), y_max = std::nan("");
  double legend_width = 250.0;           // [px] right of the plot for the legend; 0: none
  bool legend_below = false;             // the legend under the plot, the plot full width
                                         // (long entries: a design's variables by name)
  std::vector<VerticalLine> vertical_lines;
  std::vector<PointLabel> point_labels;
};

// The i-th colour of a qualitative palette (Okabe & Ito 2008, colour-blind safe).
Rgb PaletteColor(int i);
// A value in [0, 1] on the viridis colour map (endpoints and midpoints of matplotlib's).
Rgb Viridis(double t);

// Writes the chart as SVG. Throws std::runtime_error when the file cannot be written.
void WriteSvg(const Chart& chart, const std::string& path);

// Pairwise scatter plots of `points` (rows: designs, columns: variables named `names`), each dot
// coloured by `values` on viridis (lowest dark, highest yellow), one panel per pair of
// variables, with a colour bar labelled `value_label`. Designs with a NaN value are drawn as
// grey crosses (not run, failed).
// `marks`: points ringed in black and labelled in every panel (the best design, the
// references). `value_label` names the colour bar with its unit ("rut [mm]").
struct ScatterMark {
  std::vector<double> point;
  std::string label;
};
void WriteScatterMatrixSvg(const std::vector<std::string>& names,
                           const std::vector<std::vector<double>>& points,
                           const std::vector<double>& values, const std::string& value_label,
                           const std::string& title, const std::string& path,
                           const std::vector<ScatterMark>& marks = {});

// Axis ticks at "nice" numbers (1, 2, 5 × 10^k) covering [lo, hi]: Heckbert, Graphics Gems
// (1990), "Nice numbers for graph labels".
std::vector<double> NiceTicks(double lo, double hi, int target_count = 6);

}  // namespace interlock::plots
