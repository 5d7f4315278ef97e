// Variable-order (1-5) BDF/NDF integrator with quasi-constant step size: the algorithm of
// scipy.integrate.BDF (Shampine and Reichelt, "The MATLAB ODE Suite", SIAM J Sci Comput 18,
// 1997; the error estimate of Byrne and Hindmarsh), step by step, with its dense output and
// solve_ivp's event location, written in C++ so that the loop, the Newton iterations and the
// linear algebra run without Python. The Newton systems (I - c J) dx = b are solved by the
// system (NeckCore::factor and solve: the second-order form M - c Dv - c^2 Dq of size n
// rather than 2n). tests/test_core.py checks it against scipy's BDF on the same right-hand
// side. method = "CORE" runs the CVODE-style loop of cvbdf.hpp; this one is kept as the
// baseline of benchmarks/bench_core.py and of the tests.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>

#include "driver.hpp"

namespace pinneck {

template <class System>
class Bdf : public Driver<Bdf<System>, System> {
  using Base = Driver<Bdf<System>, System>;
  friend Base;

 public:
  using Base::t;
  using Base::nfev;
  using Base::njev;
  using Base::nlu;
  using Base::message;
  using Base::status;
  static constexpr int kMaxOrder = 5;
  static constexpr int kNewtonMaxIter = 4;
  static constexpr double kMinFactor = 0.2;
  static constexpr double kMaxFactor = 10.0;

  Bdf(System& sys, double t0, const Eigen::VectorXd& y0, double t_bound, double rtol,
      double atol, double max_step, const Eigen::VectorXd& t_eval)
      : Base(sys, t0, t_bound, t_eval), n_(static_cast<int>(y0.size())), rtol_(rtol),
        atol_(atol), max_step_(max_step) {
    y_ = y0;
    f_.resize(n_);
    this->rhs(t, y_, f_);
    h_abs_ = initial_step(t0, y0);
    const double eps = std::numeric_limits<double>::epsilon();
    newton_tol_ = std::max(10 * eps / rtol, std::min(0.03, std::sqrt(rtol)));
    const double kappa[kMaxOrder + 1] = {0, -0.1850, -1.0 / 9, -0.0823, -0.0415, 0};
    gamma_[0] = 0.0;
    for (int k = 1; k <= kMaxOrder; ++k) gamma_[k] = gamma_[k - 1] + 1.0 / k;
    for (int k = 0; k <= kMaxOrder; ++k) {
      alpha_[k] = (1 - kappa[k]) * gamma_[k];
      error_const_[k] = kappa[k] * gamma_[k] + 1.0 / (k + 1);
    }
    D_ = Eigen::MatrixXd::Zero(n_, kMaxOrder + 3);
    D_.col(0) = y_;
    D_.col(1) = f_ * h_abs_;
    jacobian(t, y_);
    this->g_ = this->sys_.event(y_);
    if (this->t_bound_ == t) status = 1;
  }

 private:
  int n_;
  double rtol_, atol_, max_step_;
  Eigen::VectorXd y_, f_;
  double h_abs_ = 0.0, newton_tol_ = 0.0;
  double gamma_[kMaxOrder + 1], alpha_[kMaxOrder + 1], error_const_[kMaxOrder + 1];
  Eigen::MatrixXd D_;
  int order_ = 1, n_equal_steps_ = 0;
  bool lu_valid_ = false;

  void jacobian(double tt, const Eigen::VectorXd& y) {
    ++njev;
    this->sys_.newton_data(tt, y);
  }
  double norm(const Eigen::VectorXd& x) const { return x.norm() / std::sqrt(double(x.size())); }

  double initial_step(double t0, const Eigen::VectorXd& y0) {  // common.select_initial_step
    const double interval = std::abs(this->t_bound_ - t0);
    if (interval == 0.0) return 0.0;
    const Eigen::VectorXd scale = (atol_ + y0.array().abs() * rtol_).matrix();
    const double d0 = norm((y0.array() / scale.array()).matrix());
    const double d1 = norm((f_.array() / scale.array()).matrix());
    double h0 = (d0 < 1e-5 || d1 < 1e-5) ? 1e-6 : 0.01 * d0 / d1;
    h0 = std::min(h0, interval);
    const Eigen::VectorXd y1 = y0 + h0 * f_;
    Eigen::VectorXd f1(n_);
    this->rhs(t0 + h0, y1, f1);
    const double d2 = norm(((f1 - f_).array() / scale.array()).matrix()) / h0;
    double h1;
    if (d1 <= 1e-15 && d2 <= 1e-15) {
      h1 = std::max(1e-6, h0 * 1e-3);
    } else {
      h1 = std::pow(0.01 / std::max(d1, d2), 1.0 / 2.0);
    }
    return std::min(std::min(100 * h0, h1), std::min(interval, max_step_));
  }

  static Eigen::MatrixXd compute_r(int order, double factor) {
    Eigen::MatrixXd m = Eigen::MatrixXd::Zero(order + 1, order + 1);
    for (int i = 1; i <= order; ++i)
      for (int j = 1; j <= order; ++j) m(i, j) = (i - 1 - factor * j) / i;
    m.row(0).setOnes();
    for (int i = 1; i <= order; ++i) m.row(i) = m.row(i).cwiseProduct(m.row(i - 1));
    return m;
  }

  void change_d(int order, double factor) {
    const Eigen::MatrixXd ru = compute_r(order, factor) * compute_r(order, 1.0);
    D_.leftCols(order + 1) = (D_.leftCols(order + 1) * ru).eval();
  }

  // solve_bdf_system; returns converged, and the iterations, y and d through the arguments.
  bool newton(double t_new, const Eigen::VectorXd& y_predict, double c,
              const Eigen::VectorXd& psi, const Eigen::VectorXd& scale, int& n_iter,
              Eigen::VectorXd& y, Eigen::VectorXd& d) {
    d.setZero(n_);
    y = y_predict;
    double dy_norm_old = -1.0;
    Eigen::VectorXd f(n_), b(n_), dy(n_);
    int k = 0;
    bool converged = false;
    for (; k < kNewtonMaxIter; ++k) {
      this->rhs(t_new, y, f);
      if (!f.allFinite()) break;
      b = c * f - psi - d;
      this->sys_.solve(b, dy);
      const double dy_norm = norm((dy.array() / scale.array()).matrix());
      const bool have_rate = dy_norm_old >= 0.0;
      const double rate = have_rate ? dy_norm / dy_norm_old : 0.0;
      if (have_rate && (rate >= 1 || std::pow(rate, kNewtonMaxIter - k) / (1 - rate) *
                                                 dy_norm > newton_tol_))
        break;
      y += dy;
      d += dy;
      if (dy_norm == 0 || (have_rate && rate / (1 - rate) * dy_norm < newton_tol_)) {
        converged = true;
        break;
      }
      dy_norm_old = dy_norm;
    }
    n_iter = std::min(k + 1, kNewtonMaxIter);
    return converged;
  }

  void factor(double c) {
    ++nlu;
    this->sys_.factor(c);
    lu_valid_ = true;
  }

  const Eigen::VectorXd& current() const { return y_; }

  bool step() {  // BDF._step_impl
    const double tt = t;
    const double min_step =
        10 * std::abs(std::nextafter(tt, std::numeric_limits<double>::infinity()) - tt);
    double h_abs;
    if (h_abs_ > max_step_) {
      h_abs = max_step_;
      change_d(order_, max_step_ / h_abs_);
      n_equal_steps_ = 0;
    } else if (h_abs_ < min_step) {
      h_abs = min_step;
      change_d(order_, min_step / h_abs_);
      n_equal_steps_ = 0;
    } else {
      h_abs = h_abs_;
    }
    const int order = order_;
    bool current_jac = false;
    Eigen::VectorXd y_predict(n_), scale(n_), psi(n_), y_new(n_), d(n_);
    int n_iter = 0;
    double error_norm = 0.0, safety = 0.0, t_new = tt;
    bool accepted = false;
    while (!accepted) {
      if (h_abs < min_step) {
        message = "Required step size is less than spacing between numbers.";
        return false;
      }
      double h = h_abs;
      t_new = tt + h;
      if (t_new - this->t_bound_ > 0) {
        t_new = this->t_bound_;
        change_d(order, std::abs(t_new - tt) / h_abs);
        n_equal_steps_ = 0;
        lu_valid_ = false;
      }
      h = t_new - tt;
      h_abs = std::abs(h);
      y_predict = D_.leftCols(order + 1).rowwise().sum();
      scale = (atol_ + rtol_ * y_predict.array().abs()).matrix();
      psi.setZero();
      for (int k = 1; k <= order; ++k) psi += D_.col(k) * gamma_[k];
      psi /= alpha_[order];
      bool converged = false;
      const double c = h / alpha_[order];
      while (!converged) {
        if (!lu_valid_) factor(c);
        converged = newton(t_new, y_predict, c, psi, scale, n_iter, y_new, d);
        if (!converged) {
          if (current_jac) break;
          jacobian(t_new, y_predict);
          lu_valid_ = false;
          current_jac = true;
        }
      }
      if (!converged) {
        const double fac = 0.5;
        h_abs *= fac;
        change_d(order, fac);
        n_equal_steps_ = 0;
        lu_valid_ = false;
        continue;
      }
      safety = 0.9 * (2 * kNewtonMaxIter + 1) / (2 * kNewtonMaxIter + n_iter);
      scale = (atol_ + rtol_ * y_new.array().abs()).matrix();
      error_norm = norm(((error_const_[order] * d).array() / scale.array()).matrix());
      if (error_norm > 1) {
        const double fac =
            std::max(kMinFactor, safety * std::pow(error_norm, -1.0 / (order + 1)));
        h_abs *= fac;
        change_d(order, fac);
        n_equal_steps_ = 0;
      } else {
        accepted = true;
      }
    }
    ++n_equal_steps_;
    t_old_ = tt;
    t = t_new;
    y_ = y_new;
    h_abs_ = h_abs;
    D_.col(order + 2) = d - D_.col(order + 1);
    D_.col(order + 1) = d;
    for (int i = order; i >= 0; --i) D_.col(i) += D_.col(i + 1);
    if (n_equal_steps_ < order + 1) return true;
    const double inf = std::numeric_limits<double>::infinity();
    const double error_m_norm =
        order > 1
            ? norm(((error_const_[order - 1] * D_.col(order)).array() / scale.array()).matrix())
            : inf;
    const double error_p_norm =
        order < kMaxOrder ? norm(((error_const_[order + 1] * D_.col(order + 2)).array() /
                                  scale.array())
                                     .matrix())
                          : inf;
    const double norms[3] = {error_m_norm, error_norm, error_p_norm};
    double factors[3];
    int best = 0;
    for (int k = 0; k < 3; ++k) {
      factors[k] = std::pow(norms[k], -1.0 / (order + k));
      if (factors[k] > factors[best]) best = k;
    }
    order_ = order + best - 1;
    const double fac = std::min(kMaxFactor, safety * factors[best]);
    h_abs_ *= fac;
    change_d(order_, fac);
    n_equal_steps_ = 0;
    lu_valid_ = false;
    return true;
  }

  double t_old_ = 0.0;
  // BdfDenseOutput at time tq for the current step.
  Eigen::VectorXd dense(double tq) const {
    const double h = h_abs_;
    Eigen::VectorXd y = D_.col(0);
    double p = 1.0;
    for (int k = 0; k < order_; ++k) {
      p *= (tq - (t - h * k)) / (h * (1 + k));
      y += D_.col(k + 1) * p;
    }
    return y;
  }
};

}  // namespace pinneck
