// The output channels of pinneck's compiled core (twin of pinneck.physics.channels.compute_channels):
// kinematics of the frames, the head relative to the torso, the muscle moment and the joint
// loads by inverse dynamics, one row per output sample. A "light" sample (the high-rate grid's,
// where only the head acceleration and the joint loads are read) computes the loads and the
// kinematics of the light frames only, from the inverse dynamics' own pass (its placements,
// velocities and accelerations less gravity: no forward kinematics), and leaves the other
// columns 0.
#include <stdexcept>
#include <vector>

#include <Eigen/Geometry>
#include <pinocchio/algorithm/kinematics.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/spatial/explog.hpp>

#include "core_impl.hpp"

namespace pinneck {

Mat NeckCore::channels(const Vec& t, const Mat& y, const IVec& frame_joints,
                       const Mat& frame_placements, int rel_a, int rel_b,
                       const IVec& load_joints, const IVec& light, const IVec& light_frames) {
  Impl& p = *p_;
  const int n = p.n;
  const Eigen::Index nf = frame_joints.size(), nl = load_joints.size();
  Mat out = Mat::Zero(t.size(), 18 * nf + 6 + 6 * nl);
  if (light.size() != 0 && light.size() != t.size())
    throw std::invalid_argument("channels: light needs one flag per sample (or none)");
  for (Eigen::Index f = 0; f < light_frames.size(); ++f)
    if (light_frames[f] < 0 || light_frames[f] >= nf)
      throw std::invalid_argument("channels: light_frames must index the frames");
  pin::Data kd(p.model), rd(p.model);
  std::vector<pin::SE3> place(nf);
  for (Eigen::Index f = 0; f < nf; ++f) {
    const Eigen::Matrix4d h = frame_placements.block<4, 4>(4 * f, 0);
    place[f] = pin::SE3(Eigen::Matrix3d(h.block<3, 3>(0, 0)), Eigen::Vector3d(h.block<3, 1>(0, 3)));
  }
  std::vector<Eigen::Matrix3d> r0(nf);
  Eigen::Matrix3d rel0;
  Vec an(n), qf(p.model.nq), vf(p.model.nv), af(p.model.nv), tau(n), yk(y.rows());
  std::vector<Eigen::Matrix3d> rot(nf);
  std::vector<int> path;  // a light frame's joint and its ancestors
  // the rotations are from the first sample: it is always computed in full
  std::vector<Eigen::Index> all(nf), few(light_frames.data(),
                                         light_frames.data() + light_frames.size());
  for (Eigen::Index f = 0; f < nf; ++f) all[f] = f;
  for (Eigen::Index k = 0; k < t.size(); ++k) {
    const bool full = k == 0 || light.size() == 0 || light[k] == 0;
    yk = y.col(k);
    p.accelerations(t[k], yk, an);
    for (int i = 0; i < 7; ++i) qf[i] = p.ts[i];
    for (int i = 0; i < 6; ++i) {
      vf[i] = p.ts[7 + i];
      af[i] = p.ts[13 + i];
    }
    qf.tail(n) = yk.head(n);
    vf.tail(n) = yk.segment(n, n);
    af.tail(n) = an;
    pin::rnea(p.model, rd, qf, vf, af);
    if (full) pin::forwardKinematics(p.model, kd, qf, vf, af);
    auto row = out.row(k);
    for (const Eigen::Index f : full ? all : few) {
      const int j = frame_joints[f];
      pin::SE3 oMj = pin::SE3::Identity();
      pin::Motion vj = pin::Motion::Zero(), aj = pin::Motion::Zero();
      if (full) {
        oMj = kd.oMi[j];
        vj = kd.v[j];
        aj = kd.a[j];
      } else if (j > 0) {  // from RNEA's pass: its placements, velocities, a - gravity
        path.clear();
        for (int i = j; i > 0; i = p.model.parents[i]) path.push_back(i);
        oMj = rd.liMi[path.back()];
        for (auto it = path.rbegin() + 1; it != path.rend(); ++it) oMj = oMj * rd.liMi[*it];
        vj = rd.v[j];
        aj = rd.a_gf[j] + oMj.actInv(p.model.gravity);
      }
      const pin::SE3 oMf = oMj * place[f];
      const pin::Motion vl = place[f].actInv(vj);
      const pin::Motion al = place[f].actInv(aj);
      const Eigen::Matrix3d& r = oMf.rotation();
      rot[f] = r;
      if (k == 0) r0[f] = r;
      const Eigen::Vector3d acc = r * (al.linear() + vl.angular().cross(vl.linear()));
      row.segment<3>(18 * f) = oMf.translation();
      row.segment<3>(18 * f + 3) = r * vl.linear();
      row.segment<3>(18 * f + 6) = acc;
      if (full) row.segment<3>(18 * f + 9) = pin::log3(Eigen::Matrix3d(r * r0[f].transpose()));
      row.segment<3>(18 * f + 12) = r * vl.angular();
      row.segment<3>(18 * f + 15) = r * al.angular();
    }
    const Eigen::Index base = 18 * nf;
    if (full && rel_a >= 0 && rel_b >= 0) {
      const Eigen::Matrix3d rel = rot[rel_a].transpose() * rot[rel_b];
      if (k == 0) rel0 = rel;
      row.segment<3>(base) = pin::log3(Eigen::Matrix3d(rel * rel0.transpose()));
    }
    if (full && p.spec.muscles) {
      Eigen::Vector3d moment = Eigen::Vector3d::Zero();
      tau.setZero();
      p.muscles(yk, tau, nullptr, &moment);
      row.segment<3>(base + 3) = moment;
    }
    for (Eigen::Index c = 0; c < nl; ++c) {
      const int j = load_joints[c];
      const Eigen::Matrix3d r =
          p.model.jointPlacements[j].rotation().transpose() * rd.liMi[j].rotation();
      row.segment<3>(base + 6 + 6 * c) = r * rd.f[j].linear();
      row.segment<3>(base + 9 + 6 * c) = r * rd.f[j].angular();
    }
  }
  return out;
}

}  // namespace pinneck
