// The Newton data of pinneck's compiled core (twin of NeckSystem.jacobian): the mass matrix
// and the derivatives of the generalized forces from Pinocchio's RNEA derivatives on the
// chain equivalent, the stop law's and the muscles' derivatives, and the Newton systems
// (I - c J) x = b solved in the second-order form M - c Dv - c^2 Dq (size n, not 2n).
#include <algorithm>
#include <cmath>

#include <pinocchio/algorithm/rnea-derivatives.hpp>

#include "core_impl.hpp"

namespace pinneck {

// stop_force_derivatives (diagonal): dF/dx, dF/dx'.
void NeckCore::Impl::stop_derivatives(const Vec& y, Vec& dq, Vec& dv) const {
  const Mat& t = spec.stop;
  for (int i = 0; i < n; ++i) {
    const double x = y[i] - spec.q0[i], xd = y[n + i];
    const bool over = x > t(5, i), under = x < t(4, i);
    const double slope = (over ? 1.0 : 0.0) - (under ? 1.0 : 0.0);
    const double e = over ? x - t(5, i) : (under ? t(4, i) - x : 0.0);
    // ELASTIC while moving back beyond a stop: c1b (row 7), as in stop()
    const double c1 = (spec.unloading == 2 && slope * xd < 0.0) ? t(7, i) : t(3, i);
    double grow = (t(1, i) * x + c1 * xd) * slope;
    const double kl = t(0, i) + t(1, i) * e, cl = t(2, i) + c1 * e;
    if (spec.unloading == 1) {
      double w = 1.0, dw = 0.0;
      if (over || under) {
        const double back = over ? -xd : xd;
        const double s = back / spec.band[i];
        const double sc = std::min(std::max(s, 0.0), 1.0);
        w = 1.0 - sc * sc * (3.0 - 2.0 * sc);
        if (s > 0.0 && s < 1.0) dw = -6.0 * s * (1.0 - s) * (over ? -1.0 : 1.0) / spec.band[i];
      }
      dq[i] = -(kl + grow) * w;
      dv[i] = -(cl * w + dw * (kl * x + cl * xd));
      continue;
    }
    double k = kl, c = cl;
    if (spec.unloading == 0 && ((over && xd < 0.0) || (under && xd > 0.0))) {
      k = 0.0;
      c = 0.0;
    }
    if (spec.unloading == 0 && k == 0.0) grow = 0.0;
    dq[i] = -(k + grow);
    dv[i] = -c;
  }
}

// NeckSystem.jacobian, kept in the second-order form M, Dq, Dv.
void NeckCore::Impl::newton_data(double t, const Vec& y) {
  load_torso(t);
  Vec dfq(n), dfv(n);
  stop_derivatives(y, dfq, dfv);
  stop(y, ftau);
  arms(y, ftau);
  for (int k = 0; k < m; ++k) dfq[spec.visco_index[k]] -= spec.visco_g[k] * pd[k];
  Mat gram = Mat::Zero(n, n);
  if (spec.muscles) {
    Vec unused = Vec::Zero(n);
    muscles(y, unused, &gram);
  }
  neck_accelerations(y, an);
  q.tail(n) = y.head(n);
  v.tail(n) = y.segment(n, n);
  Vec acc(model.nv);
  for (int k = 0; k < 6; ++k) acc[k] = ts[13 + k];
  acc.tail(n) = an;
  pin::computeRNEADerivatives(chain, ddata, q, v, acc);
  M = ddata.M.bottomRightCorner(n, n).triangularView<Eigen::Upper>();
  M.triangularView<Eigen::StrictlyLower>() = M.transpose().triangularView<Eigen::StrictlyLower>();
  Dq = -ddata.dtau_dq.bottomRightCorner(n, n);
  Dv = -ddata.dtau_dv.bottomRightCorner(n, n);
  Dq.diagonal() += dfq;
  Dv.diagonal() += dfv;
  if (spec.muscles) {
    Dq -= spec.kp * gram;
    Dv -= spec.kd * gram;
  }
}

void NeckCore::newton_data(double t, const Vec& y) { p_->newton_data(t, y); }

Mat NeckCore::jacobian(double t, const Vec& y) {
  p_->newton_data(t, y);
  const Impl& p = *p_;
  const int n = p.n, m = p.m;
  const Eigen::PartialPivLU<Mat> llt(p.M);
  Mat out = Mat::Zero(2 * n + m, 2 * n + m);
  out.block(0, n, n, n).setIdentity();
  out.block(n, 0, n, n) = llt.solve(p.Dq);
  out.block(n, n, n, n) = llt.solve(p.Dv);
  if (m > 0) {
    Mat e = Mat::Zero(n, m);  // d tau / d w = g1
    for (int k = 0; k < m; ++k) {
      const int i = p.spec.visco_index[k];
      const double tau1 = p.spec.visco_tau[k];
      e(i, k) = p.spec.visco_g[k];
      out(2 * n + k, i) = p.pd[k] / tau1;
      out(2 * n + k, 2 * n + k) = -1.0 / tau1;
    }
    out.block(n, 2 * n, n, m) = llt.solve(e);
  }
  return out;
}

void NeckCore::factor(double c) {
  Impl& p = *p_;
  p.c = c;
  if (p.m == 0) {
    p.lu.compute(p.M - c * p.Dv - (c * c) * p.Dq);
    return;
  }
  // The arms' rows x_w = (tau1 b_w + c dP/dx x_q) / (tau1 + c) put into the velocity rows
  p.Dqt = p.Dq;
  for (int k = 0; k < p.m; ++k) {
    const int i = p.spec.visco_index[k];
    p.Dqt(i, i) += p.spec.visco_g[k] * p.pd[k] * c / (p.spec.visco_tau[k] + c);
  }
  p.lu.compute(p.M - c * p.Dv - (c * c) * p.Dqt);
}

void NeckCore::solve(const Vec& b, Vec& x) {
  Impl& p = *p_;
  const int n = p.n, m = p.m;
  const double c = p.c;
  x.resize(2 * n + m);
  p.rhs_v.noalias() = p.M * b.segment(n, n);
  p.rhs_v.noalias() += c * ((m > 0 ? p.Dqt : p.Dq) * b.head(n));
  for (int k = 0; k < m; ++k) {
    const double tau1 = p.spec.visco_tau[k];
    p.rhs_v[p.spec.visco_index[k]] += c * tau1 / (tau1 + c) * p.spec.visco_g[k] * b[2 * n + k];
  }
  x.segment(n, n) = p.lu.solve(p.rhs_v);
  x.head(n) = b.head(n) + c * x.segment(n, n);
  for (int k = 0; k < m; ++k) {
    const double tau1 = p.spec.visco_tau[k];
    x[2 * n + k] = (tau1 * b[2 * n + k] + c * p.pd[k] * x[p.spec.visco_index[k]]) / (tau1 + c);
  }
}

}  // namespace pinneck
