// HIC's candidate windows (hic.hpp).
#include "hic.hpp"

#include <cmath>
#include <limits>

namespace pinneck {

HicCandidates hic_candidates(const double* t, const double* v, std::ptrdiff_t n, double limit,
                             double tie, double margin) {
  HicCandidates out;
  for (std::ptrdiff_t lag = 1; lag < n; ++lag) {
    std::ptrdiff_t k = -1, first = -1;
    double best_dv = -std::numeric_limits<double>::infinity();
    double dt_min = std::numeric_limits<double>::infinity();
    for (std::ptrdiff_t i = 0; i + lag < n; ++i) {
      const double dt = t[i + lag] - t[i];
      if (!(dt <= limit)) continue;
      if (first < 0) first = i;
      if (dt < dt_min) dt_min = dt;
      const double dv = v[i + lag] - v[i];
      if (dv > best_dv) {
        best_dv = dv;
        k = i;
      }
    }
    if (first < 0) break;  // no window inside: none at any longer lag either
    out.lags = lag;
    if (best_dv <= 0.0) {
      out.flat_lag.push_back(lag);
      out.flat_start.push_back(first);
      continue;
    }
    const double dt_k = t[k + lag] - t[k];
    const double floor = dt_k * std::pow(best_dv / dt_k, 2.5) * (1.0 - tie);
    const double cut = std::pow(floor * std::pow(dt_min, 1.5), 0.4) * (1.0 - margin);
    for (std::ptrdiff_t i = first; i + lag < n; ++i) {
      const double dt = t[i + lag] - t[i];
      if (dt <= limit && v[i + lag] - v[i] >= cut) {
        out.lag.push_back(lag);
        out.start.push_back(i);
      }
    }
  }
  return out;
}

}  // namespace pinneck
