// Variable-order (1-5), variable-step BDF in fixed-leading-coefficient Nordsieck form: the
// algorithm of SUNDIALS CVODE (Hindmarsh et al., "SUNDIALS: Suite of nonlinear and
// differential/algebraic equation solvers", ACM TOMS 31:363-396, 2005; Jackson and
// Sacks-Davis, ACM TOMS 6:295-318, 1980, for the fixed-leading-coefficient form; Byrne and
// Hindmarsh, ACM TOMS 1:71-96, 1975, for the Nordsieck history and its error estimates),
// written here in C++ on Eigen for pinneck's core with CVODE's constants and heuristics:
//
// * the step size changes only when it may grow by 1.5 or more (or after a failure), and the
//   order is reconsidered every q + 1 steps from the local error estimates at q - 1, q, q + 1;
// * the Newton matrix I - gamma J is factored again only when gamma changed by more than
//   30 % since the last factorization, every 20 steps, or after a failure; in between the
//   correction is scaled by 2 / (1 + gamma / gamma_lu) (CVODE's modified Newton);
// * the Jacobian is evaluated again only every 51 steps, after a convergence failure with a
//   stale Jacobian, or after a failed step's convergence failure;
// * the corrector makes at most 3 iterations, converged when its estimated error is below
//   0.1 of the error-test constant (CVODE's nlscoef); the error test uses the WRMS norm with
//   weights 1 / (rtol |y_i| + atol_i), y at the start of the step.
//
// The Newton systems (I - gamma J) x = b are solved by the system (NeckCore::factor and
// solve: the second-order form M - c Dv - c^2 Dq of size n rather than 2n). Its tests
// (tests/test_integrator.py) run it on closed-form problems through LinearOde.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "driver.hpp"
#include "cvode_parts.hpp"

namespace pinneck {

template <class System>
class Cvbdf : public Driver<Cvbdf<System>, System> {
  using Base = Driver<Cvbdf<System>, System>;
  friend Base;
  using Vec = Eigen::VectorXd;

 public:
  using Base::message;
  using Base::njev;
  using Base::nlu;
  using Base::status;
  using Base::t;
  static constexpr int kMaxOrder = cvode::kMaxOrder;
  // CVODE's constants (cvode.c): step-size heuristics ...
  static constexpr double kThresh = 1.5, kEtaMax1 = 1e4, kEtaMax2 = 10.0, kEtaMax3 = 10.0;
  static constexpr double kEtaMaxFail = 0.2, kEtaMin = 0.1, kEtaConvFail = 0.25;
  static constexpr double kAddon = 1e-6, kBias1 = 6.0, kBias2 = 6.0, kBias3 = 10.0;
  static constexpr int kSmallNst = 10, kMaxConvFails = 10, kMaxErrFails = 7;
  static constexpr int kErrFailsBeforeOrderCut = 3, kSmallErrFails = 2, kLongWait = 10;
  // ... the linear solver's reuse (cvode.c, cvode_ls.c) ...
  static constexpr double kGammaChange = 0.3, kGammaChangeBadJ = 0.2;
  static constexpr int kStepsBetweenSetups = 20, kStepsBetweenJacobians = 51;
  // ... and the corrector (cvode_nls.c, sunnonlinsol_newton.c)
  static constexpr int kMaxCorrections = 3;
  static constexpr double kRateDown = 0.3, kDivergence = 2.0;  // (nlscoef: cvode_parts)

  long error_test_failures = 0, convergence_failures = 0, newton_iterations = 0;

  // atol: one absolute tolerance per component (or one for all: size 1).
  Cvbdf(System& sys, double t0, const Vec& y0, double t_bound, double rtol, const Vec& atol,
        double max_step, const Vec& t_eval)
      : Base(sys, t0, t_bound, t_eval), n_(static_cast<int>(y0.size())), rtol_(rtol) {
    atol_ = atol.size() == 1 ? Vec::Constant(n_, atol[0]) : atol;
    hmax_inv_ = std::isfinite(max_step) && max_step > 0 ? 1.0 / max_step : 0.0;
    zn_ = Eigen::MatrixXd::Zero(n_, kMaxOrder + 1);
    zn_.col(0) = y0;
    for (Vec* v : {&ewt_, &acor_, &ycor_, &y_, &ypred_, &f_, &f_pred_, &delta_, &b_, &tmp_})
      v->setZero(n_);
    y_ = y0;
    this->g_ = this->sys_.event(y0);
    if (this->t_bound_ == t) {
      status = 1;
      return;
    }
    Vec f0(n_);
    this->rhs(t, y0, f0);
    zn_.col(1) = f0;
    set_weights();
    if (!initial_step()) {
      status = -1;
      return;
    }
    zn_.col(1) *= h_;
    hscale_ = hprime_ = h_;
  }

 private:
  int n_;
  double rtol_, hmax_inv_;
  Vec atol_, ewt_, acor_, ycor_, y_, ypred_, f_, f_pred_, delta_, b_, tmp_;
  Eigen::MatrixXd zn_;  // Nordsieck array: column j is h^j y^(j) / j!; column 5 saves acor
  double tau_[kMaxOrder + 2] = {0}, l_[kMaxOrder + 1] = {0}, tq_[6] = {0};
  int q_ = 1, qprime_ = 1, qwait_ = 2, nst_ = 0, nstlp_ = 0, nstlj_ = 0;
  double h_ = 0, hprime_ = 0, hscale_ = 0, eta_ = 1, etamax_ = kEtaMax1;
  double gamma_ = 0, gammap_ = 0, gamrat_ = 1, rl1_ = 1, crate_ = 1, acnrm_ = 0;
  double saved_tq5_ = 0;
  bool jcur_ = false;
  enum { kFirstCall, kPrevConvFail, kPrevErrFail };
  enum { kNoFailures, kFailBadJ, kFailOther };

  int L() const { return q_ + 1; }
  const Vec& current() const { return y_; }
  double wrms(const Vec& v) const {
    return std::sqrt((v.array() * ewt_.array()).square().sum() / n_);
  }
  void set_weights() { ewt_ = (rtol_ * zn_.col(0).array().abs() + atol_.array()).inverse(); }

  bool fail(const char* why) {
    char buf[200];
    std::snprintf(buf, sizeof buf, "at t = %.6g s (step %.3g s) %s", t, h_, why);
    message = buf;
    return false;
  }

  // The interpolant of the last step at tq (CVodeGetDky, k = 0).
  Vec dense(double tq) const { return cvode::interpolate(zn_, q_, (tq - t) / h_); }

  // CVODE's initial step (cvode_parts.hpp), within max_step.
  bool initial_step() {
    const char* why = nullptr;
    auto f = [this](double tt, const Vec& y, Vec& out) { this->rhs(tt, y, out); };
    if (!cvode::initial_step(f, t, this->t_bound_, zn_.col(0), zn_.col(1), ewt_, h_, why))
      return fail(why);
    if (h_ * hmax_inv_ > 1.0) h_ = 1.0 / hmax_inv_;
    return true;
  }

  // cvPredict. t_bound acts as CVODE's tstop: a step that ends within rounding of it
  // (100 eps (|t| + h), CVODE's troundoff) ends on it, so that no step shorter than the
  // spacing of numbers is left to take.
  void predict() {
    t += h_;
    const double eps = std::numeric_limits<double>::epsilon();
    const double t_bound = this->t_bound_;
    if (t > t_bound || t_bound - t <= 100 * eps * (std::abs(t) + h_)) t = t_bound;
    cvode::predict(zn_, q_);
  }

  void restore(double saved_t) {  // cvRestore
    t = saved_t;
    cvode::restore(zn_, q_);
  }

  void rescale() {  // cvRescale
    cvode::rescale(zn_, q_, eta_);
    h_ = hscale_ * eta_;
    hscale_ = h_;
  }

  // The corrector's coefficients and test quantities for this step (cvode::set_bdf),
  // and gamma = h / l1 against the factorization's.
  void set_coefficients() {
    cvode::set_bdf(q_, qwait_, h_, tau_, l_, tq_);
    rl1_ = 1.0 / l_[1];
    gamma_ = h_ * rl1_;
    if (nst_ == 0) gammap_ = gamma_;
    gamrat_ = nst_ > 0 ? gamma_ / gammap_ : 1.0;
  }

  // cvLsSetup: the Jacobian again (or the saved one), and the factorization at gamma.
  void setup(int convfail) {
    const double dgamma = std::abs(gamma_ / gammap_ - 1.0);
    const bool jbad = nst_ == 0 || nst_ >= nstlj_ + kStepsBetweenJacobians ||
                      (convfail == kFailBadJ && dgamma < kGammaChangeBadJ) ||
                      convfail == kFailOther;
    if (jbad) {
      ++njev;
      this->sys_.newton_data(t, ypred_);
      nstlj_ = nst_;
    }
    jcur_ = jbad;
    ++nlu;
    this->sys_.factor(gamma_);
    gammap_ = gamma_;
    gamrat_ = 1.0;
    crate_ = 1.0;
    nstlp_ = nst_;
  }

  // The corrector from the predictor zn_[0]: 0 converged (ycor_, acnrm_), 1 recoverable.
  int newton(bool have_f_pred) {
    ycor_.setZero();
    if (!have_f_pred) this->rhs(t, ypred_, f_pred_);
    if (!f_pred_.allFinite()) return 1;
    const Vec* f = &f_pred_;  // f at the current iterate
    double delp = 0.0;
    for (int m = 0;; ++m) {
      ++newton_iterations;
      b_ = gamma_ * *f - rl1_ * zn_.col(1) - ycor_;
      this->sys_.solve(b_, delta_);
      if (gamrat_ != 1.0) delta_ *= 2.0 / (1.0 + gamrat_);
      ycor_ += delta_;
      const double del = wrms(delta_);
      if (m > 0) crate_ = std::max(kRateDown * crate_, del / delp);
      const double dcon = del * std::min(1.0, crate_) / tq_[4];
      if (dcon <= 1.0) {
        acnrm_ = m == 0 ? del : wrms(ycor_);
        return std::isfinite(acnrm_) ? 0 : 1;
      }
      if ((m >= 1 && del > kDivergence * delp) || m + 1 >= kMaxCorrections) return 1;
      delp = del;
      y_ = ypred_ + ycor_;
      this->rhs(t, y_, f_);
      if (!f_.allFinite()) return 1;
      f = &f_;
    }
  }

  // cvNls: 0 converged, 1 failed (recoverable by a smaller step).
  int nls(int nflag) {
    int convfail = (nflag == kFirstCall || nflag == kPrevErrFail) ? kNoFailures : kFailOther;
    bool call_setup = nflag != kFirstCall || nst_ == 0 ||
                      nst_ >= nstlp_ + kStepsBetweenSetups ||
                      std::abs(gamrat_ - 1.0) > kGammaChange;
    bool have_f_pred = false;
    ypred_ = zn_.col(0);
    for (;;) {
      if (call_setup) setup(convfail);
      const int r = newton(have_f_pred);
      if (r == 0) {
        jcur_ = false;
        return 0;
      }
      if (jcur_ || !f_pred_.allFinite()) return 1;
      call_setup = true;  // stale Jacobian: again with a fresh one (or a fresh gamma)
      convfail = kFailBadJ;
      have_f_pred = true;
    }
  }

  void adjust_order(int dq) {  // cvAdjustOrder for BDF
    if (q_ == 2 && dq != 1) return;
    if (dq == 1) {
      cvode::increase_order(zn_, q_, hscale_, tau_, l_);
    } else {
      cvode::decrease_order(zn_, q_, hscale_, tau_, l_);
    }
  }

  double eta_of(double norm, int power, double bias) const {
    return 1.0 / (std::pow(bias * norm, 1.0 / power) + kAddon);
  }

  void set_eta() {  // cvSetEta
    if (eta_ < kThresh) {
      eta_ = 1.0;
      hprime_ = h_;
    } else {
      eta_ = std::min(eta_, etamax_);
      eta_ /= std::max(1.0, h_ * hmax_inv_ * eta_);
      hprime_ = h_ * eta_;
    }
  }

  void prepare_next_step(double dsm) {  // cvPrepareNextStep and cvChooseEta
    if (etamax_ == 1.0) {
      qwait_ = std::max(qwait_, 2);
      qprime_ = q_;
      hprime_ = h_;
      eta_ = 1.0;
      return;
    }
    const double etaq = eta_of(dsm, L(), kBias2);
    qprime_ = q_;
    if (qwait_ != 0) {
      eta_ = etaq;
      set_eta();
      return;
    }
    qwait_ = 2;
    double etaqm1 = 0.0, etaqp1 = 0.0;
    if (q_ > 1) etaqm1 = eta_of(wrms(zn_.col(q_)) * tq_[1], q_, kBias1);
    if (q_ != kMaxOrder && saved_tq5_ != 0.0) {
      const double cquot = (tq_[5] / saved_tq5_) * std::pow(h_ / tau_[2], L());
      tmp_ = acor_ - cquot * zn_.col(kMaxOrder);
      etaqp1 = eta_of(wrms(tmp_) * tq_[3], L() + 1, kBias3);
    }
    const double etam = std::max(etaqm1, std::max(etaq, etaqp1));
    if (etam < kThresh) {
      eta_ = 1.0;
    } else if (etam == etaq) {
      eta_ = etaq;
    } else if (etam == etaqm1) {
      eta_ = etaqm1;
      qprime_ = q_ - 1;
    } else {
      eta_ = etaqp1;
      qprime_ = q_ + 1;
      zn_.col(kMaxOrder) = acor_;
    }
    set_eta();
  }

  bool step() {  // cvStep
    const double eps = std::numeric_limits<double>::epsilon();
    if (t + hprime_ > this->t_bound_) {  // CVODE's tstop: end the last step on t_bound
      hprime_ = this->t_bound_ - t;
      eta_ = hprime_ / h_;
    }
    if (nst_ > 0 && hprime_ != h_) {  // cvAdjustParams
      if (qprime_ != q_) {
        adjust_order(qprime_ - q_);
        q_ = qprime_;
        qwait_ = L();
      }
      rescale();
    }
    const double saved_t = t;
    int ncf = 0, nef = 0, nflag = kFirstCall;
    double dsm = 0.0;
    for (;;) {
      if (h_ < 10 * eps * std::max(1.0, std::abs(t)))
        return fail("the required step size is less than the spacing between numbers");
      predict();
      set_coefficients();
      if (nls(nflag) != 0) {  // cvHandleNFlag
        ++convergence_failures;
        restore(saved_t);
        ++ncf;
        etamax_ = 1.0;
        if (ncf == kMaxConvFails)
          return fail("the corrector convergence test failed repeatedly");
        eta_ = kEtaConvFail;
        nflag = kPrevConvFail;
        rescale();
        continue;
      }
      dsm = acnrm_ * tq_[2];
      if (dsm <= 1.0) break;
      ++error_test_failures;  // cvDoErrorTest
      ++nef;
      nflag = kPrevErrFail;
      restore(saved_t);
      if (nef == kMaxErrFails) return fail("the error test failed repeatedly");
      etamax_ = 1.0;
      if (nef <= kErrFailsBeforeOrderCut) {
        eta_ = std::max(kEtaMin, eta_of(dsm, L(), kBias2));
        if (nef >= kSmallErrFails) eta_ = std::min(eta_, kEtaMaxFail);
        rescale();
      } else if (q_ > 1) {
        eta_ = kEtaMin;
        adjust_order(-1);
        --q_;
        qwait_ = L();
        rescale();
      } else {  // order 1: restart the history from f
        eta_ = kEtaMin;
        h_ *= eta_;
        hscale_ = h_;
        qwait_ = kLongWait;
        y_ = zn_.col(0);
        this->rhs(t, y_, tmp_);
        zn_.col(1) = h_ * tmp_;
      }
    }
    // cvCompleteStep
    ++nst_;
    acor_ = ycor_;
    for (int i = q_; i >= 2; --i) tau_[i] = tau_[i - 1];
    if (q_ == 1 && nst_ > 1) tau_[2] = tau_[1];
    tau_[1] = h_;
    for (int j = 0; j <= q_; ++j) zn_.col(j) += l_[j] * acor_;
    --qwait_;
    if (qwait_ == 1 && q_ != kMaxOrder) {
      zn_.col(kMaxOrder) = acor_;
      saved_tq5_ = tq_[5];
    }
    prepare_next_step(dsm);
    etamax_ = nst_ <= kSmallNst ? kEtaMax2 : kEtaMax3;
    y_ = zn_.col(0);
    set_weights();
    return true;
  }
};

}  // namespace pinneck
