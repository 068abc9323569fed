#include "optimizers/benchmark_functions.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace interlock::optimizers {
namespace {

DesignVariable Variable(const char* name, double lower, double upper) {
  DesignVariable v;
  v.name = name;
  v.lower = lower;
  v.upper = upper;
  return v;
}

}  // namespace

BenchmarkFunction Branin() {
  BenchmarkFunction f;
  f.name = "branin";
  f.space.variables = {Variable("x1", -5.0, 10.0), Variable("x2", 0.0, 15.0)};
  f.value = [](const std::vector<double>& x) {
    constexpr double pi = std::numbers::pi;
    const double b = 5.1 / (4.0 * pi * pi);
    const double c = 5.0 / pi;
    const double t = 1.0 / (8.0 * pi);
    const double u = x[1] - b * x[0] * x[0] + c * x[0] - 6.0;
    return u * u + 10.0 * (1.0 - t) * std::cos(x[0]) + 10.0;
  };
  f.minimum = 0.39788735772973816;
  f.minimizer = {std::numbers::pi, 2.275};
  f.range = 308.12909601160663 - f.minimum;
  return f;
}

BenchmarkFunction Hartmann3() {
  BenchmarkFunction f;
  f.name = "hartmann3";
  f.space.variables = {Variable("x1", 0, 1), Variable("x2", 0, 1), Variable("x3", 0, 1)};
  f.value = [](const std::vector<double>& x) {
    static constexpr double alpha[4] = {1.0, 1.2, 3.0, 3.2};
    static constexpr double a[4][3] = {{3.0, 10, 30}, {0.1, 10, 35}, {3.0, 10, 30}, {0.1, 10, 35}};
    static constexpr double p[4][3] = {{0.3689, 0.1170, 0.2673},
                                       {0.4699, 0.4387, 0.7470},
                                       {0.1091, 0.8732, 0.5547},
                                       {0.0381, 0.5743, 0.8828}};
    double sum = 0.0;
    for (int i = 0; i < 4; ++i) {
      double inner = 0.0;
      for (int j = 0; j < 3; ++j) inner += a[i][j] * (x[j] - p[i][j]) * (x[j] - p[i][j]);
      sum += alpha[i] * std::exp(-inner);
    }
    return -sum;
  };
  f.minimum = -3.8627797873327;
  f.minimizer = {0.114614, 0.555649, 0.852547};
  f.range = 0.0;  // set below from a grid
  double highest = -1e300;
  for (int i = 0; i <= 100; ++i) {
    for (int j = 0; j <= 100; ++j) {
      for (int k = 0; k <= 100; ++k) {
        highest = std::max(highest, f.value({i / 100.0, j / 100.0, k / 100.0}));
      }
    }
  }
  f.range = highest - f.minimum;
  return f;
}

}  // namespace interlock::optimizers
