// A linear system dy/dt = A y for the integrators' tests (tests/test_integrator.py): the
// closed-form solution expm(A t) y0 checks their accuracy, and the event
// 1 - max_i |y_i| / limit (as NeckCore::event) their event location.
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>

namespace pinneck {

struct LinearOde {
  Eigen::MatrixXd a;
  double limit = std::numeric_limits<double>::infinity();
  Eigen::PartialPivLU<Eigen::MatrixXd> lu;

  void rhs(double, const Eigen::VectorXd& y, Eigen::VectorXd& f) { f.noalias() = a * y; }
  void newton_data(double, const Eigen::VectorXd&) {}  // the Jacobian is a
  void factor(double c) {
    lu.compute(Eigen::MatrixXd::Identity(a.rows(), a.cols()) - c * a);
  }
  void solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) { x = lu.solve(b); }
  double event(const Eigen::VectorXd& y) const {
    if (!y.allFinite()) return -std::numeric_limits<double>::infinity();
    return 1.0 - y.cwiseAbs().maxCoeff() / limit;
  }
};

}  // namespace pinneck
