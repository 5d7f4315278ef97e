// HIC's window search, the part that visits every window (twin of
// pinneck.analysis.injury.hic_search.window_search_pairwise): for each lag j - i, the windows
// that can be the lag's best or tie with it, the rest left out by their velocity change.
#pragma once

#include <cstddef>
#include <vector>

namespace pinneck {

struct HicCandidates {
  std::vector<long> lag, start;  // the candidate windows (start, start + lag), by lag then start
  std::vector<long> flat_lag, flat_start;  // lags whose every window is 0: their first one
  long lags = 0;                           // lags with a window inside (1..lags)
};

// t: sample times [s] (increasing), v: the cumulative integral of the acceleration (n values),
// limit: the longest window [s]. A window of a lag is a candidate when its dv reaches
// (floor dt_min^1.5)^0.4 (1 - margin), floor = (1 - tie) x the value of the lag's largest dv:
// within a lag dt varies by the rounding of the times only, so no other window can reach
// (1 - tie) x the lag's best.
HicCandidates hic_candidates(const double* t, const double* v, std::ptrdiff_t n, double limit,
                             double tie, double margin);

}  // namespace pinneck
