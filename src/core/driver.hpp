// The driver shared by the compiled integrators (cvbdf.hpp, bdf.hpp): it steps until a
// bound, collects the dense output at the requested times and locates the terminal
// divergence event on the dense output (solve_ivp's event location: bisection on the
// interpolant to 4 eps). An integrator derives from Driver<Itself, System> and provides
//   bool step();                        one accepted step (false: failed, message set)
//   Eigen::VectorXd dense(double) const;  its interpolant over the last step
//   const Eigen::VectorXd& current() const;  the state at t
// and updates the public t. The System provides rhs, newton_data, factor, solve and event
// (NeckCore in neck_core.hpp, LinearOde in linear_ode.hpp).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>
#if defined(__SSE__) || defined(_M_X64)
#include <xmmintrin.h>
#endif

namespace pinneck {

// Flush denormal numbers to zero while the loop runs (restored after): the torso tables give
// angular rates of 1e-61 rad/s whose products underflow, and x86 arithmetic on denormals is
// some 100 times slower. Values below 2.2e-308 change no result.
struct FlushDenormals {
#if defined(__SSE__) || defined(_M_X64)
  unsigned int saved;
  FlushDenormals() : saved(_mm_getcsr()) { _mm_setcsr(saved | 0x8040); }
  ~FlushDenormals() { _mm_setcsr(saved); }
#endif
};

template <class Derived, class System>
class Driver {
 public:
  // status: 0 running, 1 reached t_bound, 2 a terminal event, -1 failed
  int status = 0;
  std::string message;
  long nfev = 0, njev = 0, nlu = 0, steps = 0;
  std::vector<double> ts;
  std::vector<Eigen::VectorXd> ys;
  double t_event = std::numeric_limits<double>::quiet_NaN();
  Eigen::VectorXd y_event;
  double t = 0.0;

  // Step until t >= t_stop, max_steps more steps are taken, or the run ends; returns the
  // status. The step bound lets the caller check its step and time budgets however small the
  // steps get (a chattering run can creep for ever inside one time chunk).
  int advance(double t_stop, long max_steps = std::numeric_limits<long>::max()) {
    const FlushDenormals ftz;
    Derived& self = static_cast<Derived&>(*this);
    for (long taken = 0; status == 0 && t < t_stop && taken < max_steps; ++taken) {
      const double t_old = t;
      if (!self.step()) {
        status = -1;
        break;
      }
      ++steps;
      double t_hi = t;
      const double g_new = sys_.event(self.current());
      bool hit = false;
      if ((g_ <= 0 && g_new >= 0) || (g_ >= 0 && g_new <= 0)) {
        hit = true;
        t_hi = locate_event(t_old, t);
        t_event = t_hi;
        y_event = self.dense(t_hi);
      }
      g_ = g_new;
      while (te_i_ < t_eval_.size() && t_eval_[te_i_] <= t_hi) {
        ts.push_back(t_eval_[te_i_]);
        ys.push_back(self.dense(t_eval_[te_i_]));
        ++te_i_;
      }
      if (hit) {
        status = 2;
        t = t_hi;
      } else if (t == t_bound_) {
        status = 1;
      }
    }
    return status;
  }

 protected:
  Driver(System& sys, double t0, double t_bound, const Eigen::VectorXd& t_eval)
      : sys_(sys), t_bound_(t_bound), t_eval_(t_eval) {
    t = t0;
  }

  System& sys_;
  double t_bound_;
  Eigen::VectorXd t_eval_;
  Eigen::Index te_i_ = 0;
  double g_ = 1.0;  // the event at t

  void rhs(double tt, const Eigen::VectorXd& y, Eigen::VectorXd& f) {
    ++nfev;
    sys_.rhs(tt, y, f);
  }

  // The crossing of the event in (lo, hi] (bisection on the dense output, 4 eps).
  double locate_event(double lo, double hi) const {
    const Derived& self = static_cast<const Derived&>(*this);
    const double g_lo = g_;
    const double eps = std::numeric_limits<double>::epsilon();
    for (int k = 0; k < 200 && hi - lo > 4 * eps * std::max(1.0, std::abs(hi)); ++k) {
      const double mid = 0.5 * (lo + hi);
      const double g_mid = sys_.event(self.dense(mid));
      if ((g_lo > 0) == (g_mid > 0)) lo = mid; else hi = mid;
    }
    return hi;
  }
};

}  // namespace pinneck
