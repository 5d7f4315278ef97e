// The parts of CVODE's BDF (cvbdf.hpp) that are plain functions: the Nordsieck history
// (cvPredict, cvRestore, cvRescale, CVodeGetDky), the corrector's coefficients (cvSetBDF,
// cvSetTqBDF), the order changes (cvIncreaseBDF, cvDecreaseBDF) and the initial step
// (cvHin). Column j of zn holds h^j y^(j) / j! at the current time (j = 0..q); column
// kMaxOrder saves the last correction for an order increase. tau[1..q+1] are the last step
// sizes, the most recent first.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>

namespace pinneck::cvode {

constexpr int kMaxOrder = 5;
constexpr double kNlsCoef = 0.1;  // CVODE's corrector convergence coefficient

// The prediction to t + h: zn times the Pascal matrix, by repeated additions.
inline void predict(Eigen::MatrixXd& zn, int q) {
  for (int k = 1; k <= q; ++k)
    for (int j = q; j >= k; --j) zn.col(j - 1) += zn.col(j);
}

// Undo predict (after a failed step).
inline void restore(Eigen::MatrixXd& zn, int q) {
  for (int k = 1; k <= q; ++k)
    for (int j = q; j >= k; --j) zn.col(j - 1) -= zn.col(j);
}

// A new step size h' = eta h: column j times eta^j.
inline void rescale(Eigen::MatrixXd& zn, int q, double eta) {
  double factor = eta;
  for (int j = 1; j <= q; ++j) {
    zn.col(j) *= factor;
    factor *= eta;
  }
}

// The interpolating polynomial at t + s h (s in [-1, 0] over the last step).
inline Eigen::VectorXd interpolate(const Eigen::MatrixXd& zn, int q, double s) {
  Eigen::VectorXd y = zn.col(q);
  for (int j = q - 1; j >= 0; --j) y = zn.col(j) + s * y;
  return y;
}

// The coefficients l[0..q] of the corrector polynomial for a step h after the steps tau, and
// the test quantities tq[1..5] (1, 2, 3: the local error constants at orders q - 1, q, q + 1,
// tq[1] and tq[3] only when qwait == 1; 4: the corrector's convergence bound; 5: for the
// order q + 2 derivative estimate).
inline void set_bdf(int q, int qwait, double h, const double* tau, double* l, double* tq) {
  for (int i = 0; i <= kMaxOrder; ++i) l[i] = 0.0;
  l[0] = l[1] = 1.0;
  double xi_inv = 1.0, xistar_inv = 1.0, alpha0 = -1.0, alpha0_hat = -1.0, hsum = h;
  if (q > 1) {
    for (int j = 2; j < q; ++j) {
      hsum += tau[j - 1];
      xi_inv = h / hsum;
      alpha0 -= 1.0 / j;
      for (int i = j; i >= 1; --i) l[i] += l[i - 1] * xi_inv;
    }
    alpha0 -= 1.0 / q;
    xistar_inv = -l[1] - alpha0;
    hsum += tau[q - 1];
    xi_inv = h / hsum;
    alpha0_hat = -l[1] - xi_inv;
    for (int i = q; i >= 1; --i) l[i] += l[i - 1] * xistar_inv;
  }
  const double a1 = 1.0 - alpha0_hat + alpha0, a2 = 1.0 + q * a1;
  tq[2] = std::abs(a1 / (alpha0 * a2));
  tq[5] = std::abs(a2 * xistar_inv / (l[q] * xi_inv));
  if (qwait == 1) {
    if (q > 1) {
      const double c = xistar_inv / l[q], a3 = alpha0 + 1.0 / q, a4 = alpha0_hat + xi_inv;
      tq[1] = std::abs(c * (1.0 - a4 + a3) / a3);
    } else {
      tq[1] = 1.0;
    }
    hsum += tau[q];
    xi_inv = h / hsum;
    const double a5 = alpha0 - 1.0 / (q + 1), a6 = alpha0_hat - xi_inv;
    tq[3] = std::abs((1.0 - a6 + a5) / a2 / (xi_inv * (q + 2) * a5));
  }
  tq[4] = kNlsCoef / tq[2];
}

// Order q to q + 1: the new column q + 1 from the saved correction (column kMaxOrder), the
// others adjusted by multiples of it (l: scratch for the polynomial's coefficients).
inline void increase_order(Eigen::MatrixXd& zn, int q, double hscale, const double* tau,
                           double* l) {
  for (int i = 0; i <= kMaxOrder; ++i) l[i] = 0.0;
  l[2] = 1.0;
  double alpha1 = 1.0, prod = 1.0, xiold = 1.0, alpha0 = -1.0, hsum = hscale;
  for (int j = 1; j < q; ++j) {
    hsum += tau[j + 1];
    const double xi = hsum / hscale;
    prod *= xi;
    alpha0 -= 1.0 / (j + 1);
    alpha1 += 1.0 / xi;
    for (int i = j + 2; i >= 2; --i) l[i] = l[i] * xiold + l[i - 1];
    xiold = xi;
  }
  const double a1 = (-alpha0 - alpha1) / prod;
  zn.col(q + 1) = a1 * zn.col(kMaxOrder);
  for (int j = 2; j <= q; ++j) zn.col(j) += l[j] * zn.col(q + 1);
}

// Order q to q - 1 (q > 2): columns 2..q-1 adjusted by multiples of column q.
inline void decrease_order(Eigen::MatrixXd& zn, int q, double hscale, const double* tau,
                           double* l) {
  for (int i = 0; i <= kMaxOrder; ++i) l[i] = 0.0;
  l[2] = 1.0;
  double hsum = 0.0;
  for (int j = 1; j <= q - 2; ++j) {
    hsum += tau[j];
    const double xi = hsum / hscale;
    for (int i = j + 2; i >= 2; --i) l[i] = l[i] * xi + l[i - 1];
  }
  for (int j = 2; j < q; ++j) zn.col(j) -= l[j] * zn.col(q);
}

// cvHin: h0 with WRMS(h0^2 y'' / 2) = 1 (ewt: the weights), y'' by a difference quotient of
// f(t, y, out) from (t0, y0, f0), within [100 eps t, 0.1 (t_bound - t0)] and a forward-Euler
// growth of 10 %. False (why set) if it cannot: the end too close, f not finite.
template <class F>
bool initial_step(F&& f, double t0, double t_bound, const Eigen::VectorXd& y0,
                  const Eigen::VectorXd& f0, const Eigen::VectorXd& ewt, double& h,
                  const char*& why) {
  const double eps = std::numeric_limits<double>::epsilon();
  const double tdist = t_bound - t0;
  const double tround = eps * std::max(std::abs(t0), std::abs(t_bound));
  if (tdist < 2 * tround) {
    why = "the end time is too close to the start";
    return false;
  }
  const double hlb = 100.0 * tround;
  const Eigen::ArrayXd denom = 0.1 * y0.array().abs() + ewt.array().inverse();
  const double hub_inv = (f0.array().abs() / denom).maxCoeff();
  double hub = 0.1 * tdist;
  if (hub * hub_inv > 1.0) hub = 1.0 / hub_inv;
  double hg = std::sqrt(hlb * hub), hnew = hg, hs = hg;
  if (hub < hlb) {
    h = hg;
    return true;
  }
  Eigen::VectorXd y(y0.size()), f1(y0.size());
  for (int count1 = 1; count1 <= 4; ++count1) {
    bool ok = false;
    double yddnrm = 0.0;
    for (int count2 = 1; count2 <= 4; ++count2) {
      y = y0 + hg * f0;
      f(t0 + hg, y, f1);
      if (f1.allFinite()) {
        yddnrm = std::sqrt(((f1 - f0).array() / hg * ewt.array()).square().mean());
        ok = true;
        break;
      }
      hg *= 0.2;
    }
    if (!ok) {
      if (count1 <= 2) {
        why = "the right-hand side is not finite near the start";
        return false;
      }
      hnew = hs;
      break;
    }
    hs = hg;
    hnew = (yddnrm * hub * hub > 2.0) ? std::sqrt(2.0 / yddnrm) : std::sqrt(hg * hub);
    if (count1 == 4) break;
    const double hrat = hnew / hg;
    if (hrat > 0.5 && hrat < 2.0) break;
    if (count1 > 1 && hrat > 2.0) {
      hnew = hg;
      break;
    }
    hg = hnew;
  }
  h = std::min(std::max(0.5 * hnew, hlb), hub);
  return true;
}

}  // namespace pinneck::cvode
