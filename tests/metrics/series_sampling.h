#pragma once
// Test helper shared by the metrics and run-summary tests: a Series (core/metrics/event_metrics.h)
// sampling f at t0, t0 + dt, ..., t1 (inclusive, n = round((t1 − t0) / dt) steps).

#include <cmath>
#include <functional>

#include "core/metrics/event_metrics.h"

namespace hpp::test_support {

inline Series Sample(double t0, double t1, double dt, const std::function<double(double)>& f) {
  Series s;
  const int n = static_cast<int>(std::lround((t1 - t0) / dt));
  for (int k = 0; k <= n; ++k) {
    const double t = t0 + k * dt;
    s.t_s.push_back(t);
    s.v.push_back(f(t));
  }
  return s;
}

}  // namespace hpp::test_support
