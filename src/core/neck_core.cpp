// pinneck's compiled core on Pinocchio's C++ API: see neck_core.hpp. Every function here is
// the twin of a Python one named in its comment; tests/test_core.py holds them together.
// This file: the models, the torso state, the stop law, the muscles and the right-hand
// side (one ABA sweep); jacobian.cpp: the Newton data; channels.cpp: the output channels.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>
#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/jacobian.hpp>
#include <pinocchio/algorithm/kinematics.hpp>
#include <pinocchio/spatial/explog.hpp>

#include "core_impl.hpp"

namespace pinneck {

// Pinocchio's ABA passes (LOCAL convention), driven here so that the torso's acceleration
// is prescribed in the same sweep (one ABA, not the two of prescribed_base_aba) and the
// muscles act as an external couple on the head (the generalized force of a couple M on
// the head is J_w^T M, the Python twin's form), evaluated after the first pass.
using Pass1 = pin::impl::AbaLocalConventionForwardStep1<double, 0, pin::JointCollectionDefaultTpl,
                                                        Vec, Vec>;
using Pass2 = pin::impl::AbaLocalConventionBackwardStep<double, 0, pin::JointCollectionDefaultTpl>;
using Pass3 = pin::impl::AbaLocalConventionForwardStep2<double, 0, pin::JointCollectionDefaultTpl>;

pin::JointModel NeckCore::Impl::component(int type) {
  switch (type) {
    case 0: return pin::JointModelFreeFlyer();
    case 1: return pin::JointModelRX();
    case 2: return pin::JointModelRY();
    case 3: return pin::JointModelRZ();
    case 4: return pin::JointModelPX();
    case 5: return pin::JointModelPY();
    default: return pin::JointModelPZ();
  }
}

void NeckCore::Impl::build(const Tree& tr, pin::Model& out) {
  const int nj = static_cast<int>(tr.counts.size());
  int next = 0;
  for (int k = 0; k < nj; ++k) {
    const Eigen::Matrix4d h = tr.placements.block<4, 4>(4 * k, 0);
    const pin::SE3 placement(Eigen::Matrix3d(h.block<3, 3>(0, 0)),
                             Eigen::Vector3d(h.block<3, 1>(0, 3)));
    const std::string name = "j" + std::to_string(k + 1);
    const auto parent = static_cast<pin::JointIndex>(tr.parents[k]);
    pin::JointIndex id = 0;
    if (tr.counts[k] == 1) {
      id = out.addJoint(parent, component(tr.types[next]), placement, name);
    } else {
      pin::JointModelComposite comp;
      for (int c = 0; c < tr.counts[k]; ++c) comp.addJoint(component(tr.types[next + c]));
      id = out.addJoint(parent, comp, placement, name);
    }
    next += tr.counts[k];
    const auto row = tr.inertias.row(k);
    Eigen::Matrix3d rot;
    rot << row(4), row(5), row(6), row(7), row(8), row(9), row(10), row(11), row(12);
    const pin::Inertia inertia(row(0), Eigen::Vector3d(row(1), row(2), row(3)),
                               pin::Symmetric3(rot));
    out.appendBodyToJoint(id, inertia, pin::SE3::Identity());
  }
}

NeckCore::Impl::Impl(const Spec& s, const Motion& m) : spec(s), motion(m) {
  build(s.tree, model);
  build(s.chain, chain);
  model.gravity = pin::Motion(Eigen::Vector3d(s.gravity), Eigen::Vector3d::Zero());
  chain.gravity = model.gravity;
  // Fixed-base twin: joint 1's children hang from the universe (same placements).
  std::vector<pin::JointIndex> new_id(model.njoints, 0);
  for (pin::JointIndex j = 2; j < static_cast<pin::JointIndex>(model.njoints); ++j) {
    const pin::JointIndex parent = new_id[model.parents[j]];
    const pin::JointIndex id =
        fixed.addJoint(parent, model.joints[j], model.jointPlacements[j], model.names[j]);
    fixed.appendBodyToJoint(id, model.inertias[j], pin::SE3::Identity());
    new_id[j] = id;
  }
  data = pin::Data(model);
  fdata = pin::Data(fixed);
  mdata = pin::Data(model);
  ddata = pin::Data(chain);
  n = model.nv - 6;
  q = Vec::Zero(model.nq);
  q[6] = 1.0;
  v = Vec::Zero(model.nv);
  tau = Vec::Zero(model.nv);
  fq = Vec::Zero(n);
  fv = Vec::Zero(n);
  ftau = Vec::Zero(n);
  M = Mat::Zero(n, n);
  Dq = Mat::Zero(n, n);
  Dv = Mat::Zero(n, n);
  rhs_v = Vec::Zero(n);
  an = Vec::Zero(n);
  this->m = static_cast<int>(s.visco_index.size());  // (m: the motion here)
  pd = Vec::Zero(this->m);
  lag = Vec::Zero(this->m);
}

// Activation.__call__: the tone for t <= 0, else np.interp(t, act_t, act_a) (numpy's
// formula: slope (a[j+1] - a[j]) / (t[j+1] - t[j]) times (t - t[j]) plus a[j], for
// t[j] <= t < t[j+1]; the last value from the table's end on).
double NeckCore::Impl::activation(double t) {
  const Vec& x = spec.act_t;
  const Vec& f = spec.act_a;
  const Eigen::Index m = x.size();
  if (m == 0) return 1.0;
  if (t <= 0.0) return spec.tone;
  if (t >= x[m - 1]) return f[m - 1];
  if (t < x[0]) return f[0];
  Eigen::Index j = std::min(std::max(act_hint, Eigen::Index{0}), m - 2);
  if (!(x[j] <= t && t < x[j + 1])) {
    j = static_cast<Eigen::Index>(std::upper_bound(x.data(), x.data() + m, t) - x.data()) - 1;
    act_hint = j;
  }
  const double slope = (f[j + 1] - f[j]) / (x[j + 1] - x[j]);
  return slope * (t - x[j]) + f[j];
}

// NeckSystem.__call__'s torso cache and HybridDynamics._torso_loaded (and a(t)).
void NeckCore::Impl::load_torso(double t) {
  if (t == torso_t) return;
  motion.state(t, ts);
  torso_t = t;
  act = activation(t);
  for (int k = 0; k < 7; ++k) q[k] = ts[k];
  for (int k = 0; k < 6; ++k) v[k] = ts[7 + k];
  rotating = !(ts[10] == 0.0 && ts[11] == 0.0 && ts[12] == 0.0);
  if (rotating) return;
  const double qx = ts[3], qy = ts[4], qz = ts[5], qw = ts[6];
  const double gx = spec.gravity[0], gy = spec.gravity[1], gz = spec.gravity[2];
  double lx, ly, lz;
  if (qx == 0.0 && qy == 0.0 && qz == 0.0) {
    lx = gx;
    ly = gy;
    lz = gz;
  } else {  // R^T g
    const double xx = qx * qx, yy = qy * qy, zz = qz * qz;
    const double xy = qx * qy, xz = qx * qz, yz = qy * qz;
    const double wx = qw * qx, wy = qw * qy, wz = qw * qz;
    lx = (1 - 2 * (yy + zz)) * gx + 2 * (xy + wz) * gy + 2 * (xz - wy) * gz;
    ly = 2 * (xy - wz) * gx + (1 - 2 * (xx + zz)) * gy + 2 * (yz + wx) * gz;
    lz = 2 * (xz + wy) * gx + 2 * (yz - wx) * gy + (1 - 2 * (xx + yy)) * gz;
  }
  const double* ta = ts + 13;
  fixed.gravity.linear() << lx - ta[0], ly - ta[1], lz - ta[2];
  fixed.gravity.angular() << -ta[3], -ta[4], -ta[5];
}

// StopLawEvaluator (stop law + preload) at y = [x; x'] into out (n,).
void NeckCore::Impl::stop(const Vec& y, Vec& out) const {
  const Mat& t = spec.stop;
  for (int i = 0; i < n; ++i) {
    const double x = y[i] - spec.q0[i], xd = y[n + i];
    double e = 0.0, back = 0.0;
    const bool over = x > t(5, i), under = x < t(4, i);
    if (over) {
      e = x - t(5, i);
      back = -xd;
    } else if (under) {
      e = t(4, i) - x;
      back = xd;
    }
    // ELASTIC: the growth damping while unloading is row 7, c1b (pinneck.physics.tissue.recoil)
    const double c1 = (spec.unloading == 2 && (over || under) && back > 0.0) ? t(7, i) : t(3, i);
    double k = t(0, i) + t(1, i) * e, c = t(2, i) + c1 * e;
    if (spec.unloading == 0 && (over || under) && back > 0.0) {
      k = 0.0;
      c = 0.0;
    } else if (spec.unloading == 1 && (over || under)) {
      const double s = std::min(std::max(back / spec.band[i], 0.0), 1.0);
      const double w = 1.0 - s * s * (3.0 - 2.0 * s);
      k *= w;
      c *= w;
    }
    out[i] = t(6, i) - (k * x + c * xd);
  }
}

// NeckSystem._arm (pinneck.physics.tissue.visco): P = k1 e x on the loading curve, dP/dx,
// P - w, and the arm's force -g1 (P - w).
void NeckCore::Impl::arms(const Vec& y, Vec& out) {
  if (m == 0) return;
  const Mat& t = spec.stop;
  const bool has_w = y.size() >= 2 * n + m;
  for (int k = 0; k < m; ++k) {
    const int i = spec.visco_index[k];
    const double x = y[i] - spec.q0[i];
    double e = 0.0, slope = 0.0;
    if (x > t(5, i)) {
      e = x - t(5, i);
      slope = 1.0;
    } else if (x < t(4, i)) {
      e = t(4, i) - x;
      slope = -1.0;
    }
    pd[k] = t(1, i) * (e + slope * x);
    lag[k] = has_w ? t(1, i) * e * x - y[2 * n + k] : 0.0;
    out[i] -= spec.visco_g[k] * lag[k];
  }
}

// MuscleForces._state and _drive: adds J_w^T M to tau; with gram, the derivative data;
// everything scaled by the activation a(torso_t) (NeckSystem.jacobian).
void NeckCore::Impl::muscles(const Vec& y, Vec& out, Mat* gram,
                             Eigen::Vector3d* moment) {
  q.tail(n) = y.head(n);
  v.tail(n) = y.segment(n, n);
  pin::computeJointJacobians(model, mdata, q);
  Eigen::Matrix<double, 3, Eigen::Dynamic> jac = mdata.J.bottomRows<3>();
  for (Eigen::Index k = 0; k < spec.off.size(); ++k) jac.col(spec.off[k]).setZero();
  const Eigen::Matrix3d rel =
      mdata.oMi[spec.head_joint].rotation() * Eigen::Matrix3d(spec.r0t);
  const Eigen::Vector3d e = pin::log3(rel);
  for (Eigen::Index k = 0; k < spec.muscle_axes.size(); ++k) {
    const int i = spec.muscle_axes[k];
    const double u = spec.kp * e[i] + spec.kd * jac.row(i).dot(v);
    const double th = std::tanh(u / spec.max_moment);
    const double m = -spec.max_moment * th;
    if (moment) (*moment)[i] = act * m;
    out += act * (m * jac.row(i).tail(n).transpose());
    if (gram) {
      const auto row = jac.row(i).tail(n);
      gram->noalias() += (act * (1.0 - th * th)) * (row.transpose() * row);
    }
  }
}

// The muscle couple on the head from pass 1's velocities and placements: adds it to
// d.f[head] (ABA's f holds bias minus external forces). r_root: the root's world rotation.
void NeckCore::Impl::muscle_couple(const pin::Model& m, pin::Data& d, int head,
                                   const Eigen::Matrix3d& r_root) {
  Eigen::Matrix3d r = r_root;
  for (const auto j : m.supports[head])
    if (j > 0) r = r * d.liMi[j].rotation();
  const Eigen::Vector3d w = r * d.v[head].angular();
  const Eigen::Vector3d e = pin::log3(Eigen::Matrix3d(r * Eigen::Matrix3d(spec.r0t)));
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  for (Eigen::Index k = 0; k < spec.muscle_axes.size(); ++k) {
    const int i = spec.muscle_axes[k];
    const double u = spec.kp * e[i] + spec.kd * w[i];
    moment[i] = -spec.max_moment * std::tanh(u / spec.max_moment);
  }
  d.f[head].angular() -= act * (r.transpose() * moment);
}

// One ABA sweep; with base, joint 1's acceleration is the torso's (ts[13..19)).
void NeckCore::Impl::aba_sweep(const pin::Model& m, pin::Data& d, const Vec& qq,
                                const Vec& vv, const Vec& tt, bool base,
                                const Eigen::Matrix3d& r_root) {
  const auto nj = static_cast<pin::JointIndex>(m.njoints);
  d.v[0].setZero();
  d.a_gf[0] = -m.gravity;
  d.f[0].setZero();
  d.u = tt;
  for (pin::JointIndex i = 1; i < nj; ++i)
    Pass1::run(m.joints[i], d.joints[i], typename Pass1::ArgsType(m, d, qq, vv));
  if (spec.muscles) muscle_couple(m, d, base ? spec.head_joint : spec.head_joint - 1, r_root);
  const pin::JointIndex first = base ? 2 : 1;
  for (pin::JointIndex i = nj - 1; i >= first; --i)
    Pass2::run(m.joints[i], d.joints[i], typename Pass2::ArgsType(m, d));
  if (base) {
    Eigen::Matrix<double, 6, 1> a;
    for (int k = 0; k < 6; ++k) a[k] = ts[13 + k];
    d.ddq.head<6>() = a;
    d.a_gf[1] += d.liMi[1].actInv(d.a_gf[0]);
    d.a_gf[1] += pin::Motion(a);
  }
  for (pin::JointIndex i = first; i < nj; ++i)
    Pass3::run(m.joints[i], d.joints[i], typename Pass3::ArgsType(m, d));
}

// HybridDynamics._neck_accelerations with tau_neck = ftau (stop law and preload) and the
// muscles (NeckSystem.__call__).
void NeckCore::Impl::neck_accelerations(const Vec& y, Eigen::Ref<Vec> out) {
  if (!rotating) {
    fq = y.head(n);
    fv = y.segment(n, n);
    const Eigen::Quaterniond quat(ts[6], ts[3], ts[4], ts[5]);
    aba_sweep(fixed, fdata, fq, fv, ftau, false, quat.toRotationMatrix());
    out = fdata.ddq;
    return;
  }
  q.tail(n) = y.head(n);
  v.tail(n) = y.segment(n, n);
  tau.tail(n) = ftau;
  tau.head<6>().setZero();
  aba_sweep(model, data, q, v, tau, true, Eigen::Matrix3d::Identity());
  out = data.ddq.tail(n);
}

void NeckCore::Impl::accelerations(double t, const Vec& y, Eigen::Ref<Vec> out) {
  load_torso(t);
  stop(y, ftau);
  arms(y, ftau);
  neck_accelerations(y, out);
}

NeckCore::NeckCore(const Spec& spec, const Motion& motion)
    : p_(std::make_unique<Impl>(spec, motion)) {}

NeckCore::~NeckCore() = default;

int NeckCore::n() const { return p_->n; }

int NeckCore::m() const { return p_->m; }

void NeckCore::rhs(double t, const Vec& y, Vec& f) {
  const int n = p_->n;
  const int m = p_->m;
  f.resize(2 * n + m);
  f.head(n) = y.segment(n, n);
  p_->accelerations(t, y, f.segment(n, n));
  if (m > 0) f.tail(m) = p_->lag.cwiseQuotient(p_->spec.visco_tau);
}

void NeckCore::accelerations(double t, const Vec& y, Eigen::Ref<Vec> a) {
  p_->accelerations(t, y, a);
}

void NeckCore::tissue_forces(const Vec& y, Vec& tau) {
  tau.resize(p_->n);
  p_->stop(y, tau);
  p_->arms(y, tau);
}

void NeckCore::muscle_forces(double t, const Vec& y, Vec& tau) {
  p_->load_torso(t);
  tau = Vec::Zero(p_->n);
  if (p_->spec.muscles) p_->muscles(y, tau, nullptr);
}

double NeckCore::activation(double t) { return p_->activation(t); }

double NeckCore::event(const Vec& y) const {
  const int n = p_->n;
  double worst = 0.0;
  for (int i = 0; i < n; ++i) {
    const double r = std::abs(y[i]) / p_->spec.limits[i];
    if (!std::isfinite(r) || !std::isfinite(y[n + i]))
      return -std::numeric_limits<double>::infinity();
    worst = std::max(worst, r);
  }
  return 1.0 - worst;
}

void NeckCore::torso(double t, double* out) { p_->motion.state(t, out); }

void NeckCore::timings(double t, const Vec& y, int reps, double& rhs_us, double& aba_us) {
  using clock = std::chrono::steady_clock;
  Vec f(2 * p_->n + p_->m);
  rhs(t, y, f);
  auto start = clock::now();
  for (int k = 0; k < reps; ++k) {
    p_->torso_t = std::numeric_limits<double>::quiet_NaN();  // a new time every call
    rhs(t, y, f);
  }
  rhs_us = std::chrono::duration<double, std::micro>(clock::now() - start).count() / reps;
  Impl& p = *p_;
  p.q.tail(p.n) = y.head(p.n);
  p.v.tail(p.n) = y.segment(p.n, p.n);
  start = clock::now();
  for (int k = 0; k < reps; ++k) pin::aba(p.model, p.data, p.q, p.v, p.tau, pin::Convention::LOCAL);
  aba_us = std::chrono::duration<double, std::micro>(clock::now() - start).count() / reps;
}

}  // namespace pinneck
