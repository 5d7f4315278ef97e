// pinneck's compiled core: the right-hand side of the neck's equations of motion and its
// Jacobian on Pinocchio's C++ API (the compiled twin of pinneck.physics.simulate.NeckSystem).
//
// This header holds no Pinocchio include (pimpl), so that only neck_core.cpp pays for
// Pinocchio's templates at compile time.
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>
#include <memory>
#include <vector>

namespace pinneck {

using Vec = Eigen::VectorXd;
using Mat = Eigen::MatrixXd;
using IVec = Eigen::VectorXi;

// One scalar piecewise polynomial (scipy PPoly as pinneck.physics.excitation.profiles.FastPoly):
// breakpoints x (m + 1) and, per piece, the coefficients highest degree first.
struct Poly {
  std::vector<double> x;
  Mat c;  // (pieces, degree + 1)
  int hint = 0;
  // Index of the piece holding t and the offset into it (FastPoly.piece).
  int piece(double t, double& dt);
  double at_piece(int i, double dt) const;
  double operator()(double t) const;  // FastPoly.__call__ (end pieces extrapolate)
};

// An acceleration profile of the driven point [m/s^2] with its integrals.
struct Profile {
  int kind = 0;  // 0 zero, 1 half sine, 2 spline (SplineProfile)
  double peak = 0.0, duration = 1.0, start = 0.0;
  Poly a, v, x;
  double t0 = 0.0, t1 = 0.0, v1 = 0.0, x1 = 0.0;
  void avp(double t, double& acc, double& vel, double& pos);
};

// The torso's rotation angle [rad] (AngleProfile; plus offset: pinneck.occupant.posture.OffsetAngle).
struct Angle {
  bool none = true;
  double offset = 0.0;  // start angle [rad] added to the profile
  Poly f, d1, d2;
  double lo = 0.0, hi = 0.0;
  void eval(double t, double& th, double& dth, double& ddth);
};

// The prescribed torso motion (TorsoMotion.state_values).
struct Motion {
  Profile tx, ty, tz;
  Angle rot;
  double axis[3] = {0.0, 1.0, 0.0};
  double point[3] = {0.0, 0.0, 0.0};
  // The torso state at t: q (7), v (6), a (6) into out[0..19).
  void state(double t, double* out);
};

// Model description handed over from Python (pinneck.physics.core.spec_of).
// A Pinocchio model as arrays: per joint 1.. its number of components and their types
// (0 free flyer, 1-3 RX RY RZ, 4-6 PX PY PZ; more than one component: a composite joint),
// its parent (0: universe), its placement and its body's inertia.
struct Tree {
  IVec counts;      // components per joint
  IVec types;       // component types, flattened
  IVec parents;
  Mat placements;   // (4 * joints, 4): homogeneous joint placements, stacked
  Mat inertias;     // (joints, 13): mass, lever (3), rotational inertia (9, row-major)
};

struct Spec {
  Tree tree;        // the model (composite joints): ABA and the muscles' Jacobian
  Tree chain;       // its 1-DOF chain equivalent: exact RNEA derivatives for the Jacobian
  Vec gravity;      // (3,) world [m/s^2]
  Mat stop;         // (8, n): k0, k1, c0, c1, xmin, xmax, preload, c1b (c1 while unloading)
  Vec band;         // (n,) rate band of the smooth-zero unloading
  int unloading = 2;  // 0 zero, 1 smooth zero, 2 elastic
  bool muscles = false;
  double kp = 0.0, kd = 0.0, max_moment = 1.0;
  IVec muscle_axes;  // world axes 0..2
  Mat r0t;           // (3, 3): transpose of the head's upright rotation
  int head_joint = 0;  // joint of the head (model)
  IVec off;          // velocity columns that do not support the head
  Vec limits;        // (n,) divergence limit per coordinate [m or rad]
  Vec q0;            // (n,) the start posture, the stop law's neutral (pinneck.occupant.posture)
  // The muscles' activation a(t) (pinneck.physics.activation.Activation): its table (times [s],
  // values [-]) interpolated as np.interp, the tone for t <= 0; empty: a(t) = 1.
  Vec act_t, act_a;
  double tone = 1.0;
  // The stops' viscoelastic arms (pinneck.physics.tissue.visco.ViscoArrays): the coordinate of
  // each (m), its relaxation strength g1 [-] and time tau1 [s]. Each adds a state w [N m or N]
  // after [q; v]: y = [q; v; w]. Empty: no arm, y = [q; v].
  IVec visco_index;
  Vec visco_g, visco_tau;
};

class NeckCore {
 public:
  NeckCore(const Spec& spec, const Motion& motion);
  ~NeckCore();
  NeckCore(const NeckCore&) = delete;
  NeckCore& operator=(const NeckCore&) = delete;

  int n() const;
  // Number of viscoelastic arm states after [q; v] (0: none).
  int m() const;
  // dy/dt = [v; a; (P - w) / tau1] at (t, y = [q; v; w]) (no w without arms).
  void rhs(double t, const Vec& y, Vec& f);
  // Neck accelerations a(t, q, v), shape (n,).
  void accelerations(double t, const Vec& y, Eigen::Ref<Vec> a);
  // Tissue forces (stop law + preload + arms; relaxed arms if y holds no w) and muscle
  // forces, shape (n,).
  void tissue_forces(const Vec& y, Vec& tau);
  void muscle_forces(double t, const Vec& y, Vec& tau);
  // The muscles' activation a(t) [-] (Activation.__call__; 1 without one).
  double activation(double t);
  // The Newton data at (t, y): M, Dq = d(tau - RNEA)/dq, Dv (each n x n).
  void newton_data(double t, const Vec& y);
  // The full Jacobian df/dy (2n + m square), from newton_data.
  Mat jacobian(double t, const Vec& y);
  // Factor the Newton matrix of (I - c J) in its second-order form M - c Dv - c^2 Dq (the
  // arms' states eliminated: Dq gains g1 dP/dx c / (tau1 + c) on their coordinates).
  void factor(double c);
  // x = (I - c J)^-1 b for the c of the last factor().
  void solve(const Vec& b, Vec& x);
  // Divergence event 1 - max |q_i| / limit_i (-inf when not finite).
  double event(const Vec& y) const;
  void torso(double t, double* out);
  // Channels at the output times (pinneck.physics.channels.compute_channels): per frame (parent
  // joint, placement) pos, vel, acc (classical), rot (from the first sample), angvel,
  // angacc in the world frame (18 numbers); then the head's rotation relative to the torso
  // (frames rel_a, rel_b), the muscle moment (3) and per joint in load_joints the load
  // (force, moment) in its joint frame on the lower body (6). One row per sample. Samples
  // flagged in light (size 0: none; the first sample never) get only the frames in
  // light_frames (without their rot) and the loads; their other columns stay 0.
  Mat channels(const Vec& t, const Mat& y, const IVec& frame_joints, const Mat& frame_placements,
               int rel_a, int rel_b, const IVec& load_joints, const IVec& light,
               const IVec& light_frames);
  // Mean wall time [us] of one right-hand side and of one ABA of the model at (t, y).
  void timings(double t, const Vec& y, int reps, double& rhs_us, double& aba_us);

 private:
  struct Impl;
  std::unique_ptr<Impl> p_;
};

}  // namespace pinneck
