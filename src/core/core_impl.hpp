// The state of pinneck's compiled core (NeckCore::Impl): the Pinocchio models and data,
// the torso state and the Newton data. Internal: included by the core's translation units
// only (neck_core.cpp: construction, torso, stop law, muscles and the ABA sweep;
// jacobian.cpp: the Newton data and systems; channels.cpp: the output channels).
#pragma once

#include <Eigen/LU>
#include <limits>
#include <string>

#include <pinocchio/multibody/data.hpp>
#include <pinocchio/multibody/model.hpp>

#include "neck_core.hpp"

namespace pinneck {

namespace pin = pinocchio;

struct NeckCore::Impl {
  Spec spec;
  Motion motion;
  int n = 0;
  pin::Model model;  // the model (composite joints): free flyer first
  pin::Model chain;  // its chain equivalent (pinneck.occupant.model.chain_equivalent)
  pin::Model fixed;  // the model's fixed-base twin (pinneck.physics.dynamics.fixed_base_equivalent)
  pin::Data data, fdata, mdata, ddata;
  Vec q, v, tau, fq, fv, ftau;
  double torso_t = std::numeric_limits<double>::quiet_NaN();
  double ts[19] = {0};
  bool rotating = false;
  double act = 1.0;  // the muscles' activation at torso_t
  Eigen::Index act_hint = 0;
  // Newton data
  Mat M, Dq, Dv, Dqt;  // Dqt: Dq with the arms' states eliminated for the factor's c
  Eigen::PartialPivLU<Mat> lu;
  double c = 0.0;
  Vec rhs_v, an;
  // The viscoelastic arms: their number, dP/dx and P - w at the last evaluation
  int m = 0;
  Vec pd, lag;

  static pin::JointModel component(int type);
  static void build(const Tree& tr, pin::Model& out);
  Impl(const Spec& s, const Motion& m);
  // NeckSystem.__call__'s torso cache and HybridDynamics._torso_loaded (and a(t)).
  void load_torso(double t);
  // Activation.__call__: the table interpolated as np.interp (clamped past its end).
  double activation(double t);
  // StopLawEvaluator (stop law + preload) at y = [x; x'] into out (n,).
  void stop(const Vec& y, Vec& out) const;
  // NeckSystem._arm: each arm's P = k1 e x, dP/dx (pd) and P - w (lag; 0 when y holds no w),
  // and its force -g1 (P - w) added to out.
  void arms(const Vec& y, Vec& out);
  // stop_force_derivatives (diagonal): dF/dx, dF/dx'.
  void stop_derivatives(const Vec& y, Vec& dq, Vec& dv) const;
  // MuscleForces._state and _drive: adds J_w^T M to tau; with gram, the derivative data.
  void muscles(const Vec& y, Vec& out, Mat* gram, Eigen::Vector3d* moment = nullptr);
  // The muscle couple on the head from pass 1's velocities and placements: adds it to
  // d.f[head] (ABA's f holds bias minus external forces). r_root: the root's world rotation.
  void muscle_couple(const pin::Model& m, pin::Data& d, int head, const Eigen::Matrix3d& r_root);
  // One ABA sweep; with base, joint 1's acceleration is the torso's (ts[13..19)).
  void aba_sweep(const pin::Model& m, pin::Data& d, const Vec& qq, const Vec& vv,
                 const Vec& tt, bool base, const Eigen::Matrix3d& r_root);
  // HybridDynamics._neck_accelerations with tau_neck = ftau (stop law and preload) and the
  // muscles (NeckSystem.__call__).
  void neck_accelerations(const Vec& y, Eigen::Ref<Vec> out);
  void accelerations(double t, const Vec& y, Eigen::Ref<Vec> out);
  // NeckSystem.jacobian, kept in the second-order form M, Dq, Dv.
  void newton_data(double t, const Vec& y);
};

}  // namespace pinneck
