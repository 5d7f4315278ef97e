// The prescribed torso motion of pinneck's compiled core (twins of pinneck.physics.excitation's
// FastPoly, HalfSine, SplineProfile, AngleProfile and TorsoMotion.state_values): no
// Pinocchio here, so this file compiles in seconds.
#include <algorithm>
#include <cmath>

#include "neck_core.hpp"

namespace pinneck {

namespace {
constexpr double kPi = 3.14159265358979323846;  // math.pi
}  // namespace

int Poly::piece(double t, double& dt) {
  const int last = static_cast<int>(c.rows()) - 1;
  int i = hint;
  if (i < last && x[i] <= t && t < x[i + 1]) {
    dt = t - x[i];
    return i;
  }
  i = static_cast<int>(std::upper_bound(x.begin(), x.end(), t) - x.begin()) - 1;
  i = std::min(std::max(i, 0), last);
  hint = i;
  dt = t - x[i];
  return i;
}

double Poly::at_piece(int i, double dt) const {
  double acc = 0.0;
  for (Eigen::Index k = 0; k < c.cols(); ++k) acc = acc * dt + c(i, k);
  return acc;
}

double Poly::operator()(double t) const {
  const int last = static_cast<int>(c.rows()) - 1;
  int i = static_cast<int>(std::upper_bound(x.begin(), x.end(), t) - x.begin()) - 1;
  i = std::min(std::max(i, 0), last);
  return at_piece(i, t - x[i]);
}

void Profile::avp(double t, double& acc, double& vel, double& pos) {
  if (kind == 0) {  // ZeroProfile
    acc = vel = pos = 0.0;
  } else if (kind == 1) {  // HalfSine.avp
    const double tau = t - start;
    if (tau <= 0.0) {
      acc = vel = pos = 0.0;
      return;
    }
    const double w = kPi / duration;
    const double amp = peak / w;
    if (tau >= duration) {
      const double vv = 2.0 * amp;
      acc = 0.0;
      vel = vv;
      pos = amp * duration + vv * (tau - duration);
      return;
    }
    const double s = std::sin(w * tau), co = std::cos(w * tau);
    acc = peak * s;
    vel = amp * (1.0 - co);
    pos = amp * (tau - s / w);
  } else {  // SplineProfile.avp
    if (t <= t0) {
      acc = vel = pos = 0.0;
      return;
    }
    if (t >= t1) {
      acc = 0.0;
      vel = v1;
      pos = x1 + v1 * (t - t1);
      return;
    }
    double dt;
    const int i = a.piece(t, dt);
    acc = a.at_piece(i, dt);
    vel = v.at_piece(i, dt);
    pos = x.at_piece(i, dt);
  }
}

// AngleProfile.__call__ (plus OffsetAngle's offset)
void Angle::eval(double t, double& th, double& dth, double& ddth) {
  if (none) {
    th = offset;
    dth = ddth = 0.0;
    return;
  }
  const double tc = std::min(std::max(t, lo), hi);
  if (tc != t) {
    th = f(tc) + offset;
    dth = ddth = 0.0;
    return;
  }
  double dt;
  const int i = f.piece(t, dt);
  th = f.at_piece(i, dt) + offset;
  dth = d1.at_piece(i, dt);
  ddth = d2.at_piece(i, dt);
}

void Motion::state(double t, double* o) {  // TorsoMotion.state_values
  double ax, vx, px, ay, vy, py, az, vz, pz, theta, dtheta, ddtheta;
  tx.avp(t, ax, vx, px);
  ty.avp(t, ay, vy, py);
  tz.avp(t, az, vz, pz);
  rot.eval(t, theta, dtheta, ddtheta);
  const double dx = point[0], dy = point[1], dz = point[2];
  if (theta == 0.0 && dtheta == 0.0 && ddtheta == 0.0) {
    const double vals[19] = {px - dx, py - dy, pz - dz, 0.0, 0.0, 0.0, 1.0, vx, vy, vz,
                             0.0, 0.0, 0.0, ax, ay, az, 0.0, 0.0, 0.0};
    std::copy(vals, vals + 19, o);
    return;
  }
  const double ux = axis[0], uy = axis[1], uz = axis[2];
  const double c = std::cos(theta), s = std::sin(theta), k = 1.0 - c;
  const double r00 = c + ux * ux * k, r01 = ux * uy * k - uz * s, r02 = ux * uz * k + uy * s;
  const double r10 = uy * ux * k + uz * s, r11 = c + uy * uy * k, r12 = uy * uz * k - ux * s;
  const double r20 = uz * ux * k - uy * s, r21 = uz * uy * k + ux * s, r22 = c + uz * uz * k;
  const double rx = r00 * dx + r01 * dy + r02 * dz;
  const double ry = r10 * dx + r11 * dy + r12 * dz;
  const double rz = r20 * dx + r21 * dy + r22 * dz;
  const double wx = ux * dtheta, wy = uy * dtheta, wz = uz * dtheta;
  const double alx = ux * ddtheta, aly = uy * ddtheta, alz = uz * ddtheta;
  const double wrx = wy * rz - wz * ry, wry = wz * rx - wx * rz, wrz = wx * ry - wy * rx;
  const double arx = aly * rz - alz * ry, ary = alz * rx - alx * rz, arz = alx * ry - aly * rx;
  const double wwx = wy * wrz - wz * wry, wwy = wz * wrx - wx * wrz, wwz = wx * wry - wy * wrx;
  const double vox = vx - wrx, voy = vy - wry, voz = vz - wrz;
  const double aox = ax - arx - wwx, aoy = ay - ary - wwy, aoz = az - arz - wwz;
  const double sh = std::sin(0.5 * theta);
  const double lvx = r00 * vox + r10 * voy + r20 * voz;
  const double lvy = r01 * vox + r11 * voy + r21 * voz;
  const double lvz = r02 * vox + r12 * voy + r22 * voz;
  const double lax = r00 * aox + r10 * aoy + r20 * aoz - (wy * lvz - wz * lvy);
  const double lay = r01 * aox + r11 * aoy + r21 * aoz - (wz * lvx - wx * lvz);
  const double laz = r02 * aox + r12 * aoy + r22 * aoz - (wx * lvy - wy * lvx);
  const double vals[19] = {px - rx, py - ry, pz - rz, ux * sh, uy * sh, uz * sh,
                           std::cos(0.5 * theta), lvx, lvy, lvz, wx, wy, wz, lax, lay, laz,
                           alx, aly, alz};
  std::copy(vals, vals + 19, o);
}

}  // namespace pinneck
