#pragma once
// Nelder & Mead 1965, "A simplex method for function minimization", with the standard
// coefficients (reflection 1, expansion 2, contraction 1/2, shrink 1/2) and the ordering and
// tie-breaking rules of Lagarias, Reeds, Wright & Wright 1998, "Convergence properties of the
// Nelder-Mead simplex method in low dimensions". Derivative-free, for the small smooth-ish
// problems of the LTC fit (ltc_fit.h); deterministic.

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

namespace penumbra {

template <int N>
struct NelderMeadResult {
  std::array<double, N> x{};
  double value = 0;
  int evaluations = 0;
  bool converged = false;
};

// Minimises f(std::array<double, N>) from 'start', with an initial simplex of start and
// start + step[i] e_i. Stops when the values at the simplex vertices agree to relTolerance
// (relative to the best, plus absTolerance) and the simplex is no larger than xTolerance in
// every coordinate (both, as scipy's fmin), or after maxEvaluations calls of f.
template <int N, typename F>
NelderMeadResult<N> MinimizeNelderMead(F&& f, const std::array<double, N>& start, const std::array<double, N>& step,
                                       int maxEvaluations, double relTolerance, double absTolerance,
                                       double xTolerance) {
  using Point = std::array<double, N>;
  std::array<Point, N + 1> x;
  std::array<double, N + 1> fx;
  int evaluations = 0;
  auto eval = [&](const Point& p) {
    ++evaluations;
    const double v = f(p);
    return std::isfinite(v) ? v : HUGE_VAL;
  };
  // Build the initial simplex.
  for (int i = 0; i <= N; ++i) {
    x[i] = start;
    if (i > 0) x[i][i - 1] += step[i - 1];
    fx[i] = eval(x[i]);
  }
  std::array<int, N + 1> order;
  bool converged = false;
  while (true) {
    // Order the vertices best to worst (stable: ties keep their earlier order).
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return fx[a] < fx[b]; });
    const int best = order[0], worst = order[N], secondWorst = order[N - 1];

    // Test convergence: values and positions.
    bool small = std::abs(fx[worst] - fx[best]) <= relTolerance * std::abs(fx[best]) + absTolerance;
    for (int i = 0; i <= N && small; ++i)
      for (int k = 0; k < N && small; ++k) small = std::abs(x[i][k] - x[best][k]) <= xTolerance;
    if (small) {
      converged = true;
      break;
    }
    if (evaluations >= maxEvaluations) break;

    // Centroid of all vertices but the worst.
    Point centroid{};
    for (int i = 0; i <= N; ++i)
      if (i != worst)
        for (int k = 0; k < N; ++k) centroid[k] += x[i][k] / N;
    auto along = [&](double t) {  // centroid + t (centroid - worst)
      Point p;
      for (int k = 0; k < N; ++k) p[k] = centroid[k] + t * (centroid[k] - x[worst][k]);
      return p;
    };

    // Reflect, then expand or contract.
    const Point reflected = along(1);
    const double fReflected = eval(reflected);
    if (fReflected < fx[best]) {
      const Point expanded = along(2);
      const double fExpanded = eval(expanded);
      if (fExpanded < fReflected) {
        x[worst] = expanded, fx[worst] = fExpanded;
      } else {
        x[worst] = reflected, fx[worst] = fReflected;
      }
      continue;
    }
    if (fReflected < fx[secondWorst]) {
      x[worst] = reflected, fx[worst] = fReflected;
      continue;
    }
    const bool outside = fReflected < fx[worst];
    const Point contracted = along(outside ? 0.5 : -0.5);
    const double fContracted = eval(contracted);
    if (fContracted < (outside ? fReflected : fx[worst])) {
      x[worst] = contracted, fx[worst] = fContracted;
      continue;
    }
    // Shrink towards the best vertex.
    for (int i = 0; i <= N; ++i) {
      if (i == best) continue;
      for (int k = 0; k < N; ++k) x[i][k] = x[best][k] + 0.5 * (x[i][k] - x[best][k]);
      fx[i] = eval(x[i]);
    }
  }
  const int best = int(std::min_element(fx.begin(), fx.end()) - fx.begin());
  return {x[best], fx[best], evaluations, converged};
}

}  // namespace penumbra
