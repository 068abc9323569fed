// Analytic test problems with known minima for benchmarking searches (`interlock bench search`)
// and for the surrogate search's correctness tests: noise-free functions, their boxes and
// their global minima. The noise is the caller's (it decides how noisy and with which seed).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "optimizers/design_space.h"

namespace interlock::optimizers {

struct BenchmarkFunction {
  std::string name;
  DesignSpace space;
  std::function<double(const std::vector<double>&)> value;  // noise-free
  double minimum = 0.0;                                      // global minimum over the box
  std::vector<double> minimizer;                             // one global minimizer
  // max - min of the function over the box (from the literature's corner value or a fine grid;
  // see the definitions), the scale of the benchmark's noise levels.
  double range = 0.0;
};

// Branin–Hoo on [-5, 10] x [0, 15] (Dixon & Szegő 1978; the form of Forrester, Sóbester & Keane
// 2008, "Engineering Design via Surrogate Modelling", Appendix A): three global minima of
// 0.397887, at (-pi, 12.275), (pi, 2.275) and (9.42478, 2.475); its maximum over the box is
// at the corner (-5, 0), 308.129, which makes the range 307.731.
BenchmarkFunction Branin();

// Hartmann-3 on [0, 1]^3 (Dixon & Szegő 1978): one global minimum of -3.86278 at
// (0.114614, 0.555649, 0.852547), several local minima; its maximum over the box, about
// -0.00004 (computed on a 101^3 grid at construction), makes the range 3.8627.
BenchmarkFunction Hartmann3();

}  // namespace interlock::optimizers
