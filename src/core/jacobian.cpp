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
    double grow = (t(1, i) * x + t(3, i) * xd) * slope;
    const double kl = t(0, i) + t(1, i) * e, cl = t(2, i) + t(3, i) * e;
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
  Mat gram = Mat::Zero(n, n);
  if (spec.muscles) {
    Vec unused = Vec::Zero(n);
    muscles(y, unused, &gram);
  }
  neck_accelerations(y, an);
  q.tail(n) = y.head(n);
  v.tail(n) = y.tail(n);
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
  const int n = p_->n;
  const Eigen::PartialPivLU<Mat> llt(p_->M);
  Mat out = Mat::Zero(2 * n, 2 * n);
  out.topRightCorner(n, n).setIdentity();
  out.bottomLeftCorner(n, n) = llt.solve(p_->Dq);
  out.bottomRightCorner(n, n) = llt.solve(p_->Dv);
  return out;
}

void NeckCore::factor(double c) {
  p_->c = c;
  p_->lu.compute(p_->M - c * p_->Dv - (c * c) * p_->Dq);
}

void NeckCore::solve(const Vec& b, Vec& x) {
  const int n = p_->n;
  const double c = p_->c;
  x.resize(2 * n);
  p_->rhs_v.noalias() = p_->M * b.tail(n);
  p_->rhs_v.noalias() += c * (p_->Dq * b.head(n));
  x.tail(n) = p_->lu.solve(p_->rhs_v);
  x.head(n) = b.head(n) + c * x.tail(n);
}

}  // namespace pinneck
