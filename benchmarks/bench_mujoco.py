"""pinneck side by side with MuJoCo on the same chain, linear tissue, same pulse and gravity.

Run: ``python benchmarks/bench_mujoco.py [--quick]`` (needs ``pip install mujoco``).

The MJCF is built by code from the loaded :class:`~pinneck.occupant.model.NeckModel`: one MuJoCo
body per connection, placed at the joint frame, carrying the same mass, mass centre and inertia,
with the connection's free components as joints of that ONE body (3 slides then hinges
about Z, Y, X, which MuJoCo applies in order: exactly our composite joint). Joint stiffness
and damping are our k0 and c0 (the stop law's k1 = c1 = 0 and its range made huge on our
side); our static preload that holds the upright posture is applied as constant
``qfrc_applied``. The torso translates only (a half-sine sled pulse in X): MuJoCo welds it to
the world and applies the exact fictitious force -m_i a(t) at every body's mass centre from
a control callback, which MuJoCo calls at every Runge-Kutta stage with the stage's time.

Accuracy: the error of the head rotation about Y (channel ``head.rot.y``, sampled every
1 ms) against a tight reference of the same engine (ours: DOP853 rtol 1e-10; MuJoCo: RK4
with a 1 µs step), and the two references' difference from each other.
"""

from __future__ import annotations

import argparse
import time
import tomllib
from pathlib import Path

import numpy as np
import pinocchio as pin
from _common import table

from pinneck.occupant.model import load_model
from pinneck.physics.excitation import HalfSine, TorsoMotion, ZeroProfile
from pinneck.physics.simulate import IntegrationOptions, NeckSystem, simulate
from pinneck.physics.tissue import load_tissue, tissue_from_dict

PEAK, DURATION, T_END, DT_OUT = -150.0, 0.12, 0.3, 1e-3


def linear_tissue():
    """The placeholder tissue set with k1 = c1 = 0 and a huge range: linear springs, dampers.

    (A fixed, bundled set, so that the comparison does not move with the default set; the
    linearised calibrated set lets the neck fold past the ZYX singularity.)
    """
    data = tomllib.loads(Path(load_tissue("placeholder").source).read_text())
    for table_ in [*data.get("defaults", {}).values(),
                   *(c for j in data.get("joints", {}).values() for c in j.values())]:
        table_.update(k1=0.0, c1=0.0, xmin=-1e3, xmax=1e3)
    return tissue_from_dict(data, source="placeholder tissue, linearised")


def build_mjcf(neck, tissue, timestep: float) -> str:
    """MJCF of the chain: torso welded to the world, one body per connection."""
    model = neck.model
    params = tissue.arrays_for(neck)
    axes = {"x": "1 0 0", "y": "0 1 0", "z": "0 0 1", "rx": "1 0 0", "ry": "0 1 0",
            "rz": "0 0 1"}
    by_joint = {c.joint_id: c for c in neck.connections}
    children: dict[int, list[int]] = {}
    for jid in range(2, model.njoints):
        children.setdefault(model.parents[jid], []).append(jid)

    def f(*xs) -> str:
        return " ".join(repr(float(x)) for x in xs)

    def body(jid: int, depth: int) -> list[str]:
        c = by_joint[jid]
        pl = model.jointPlacements[jid]
        quat = pin.Quaternion(pl.rotation)
        inertia = model.inertias[jid]
        ii = inertia.inertia
        pad = "  " * depth
        lines = [f'{pad}<body name="{c.child}" pos="{f(*pl.translation)}" '
                 f'quat="{f(quat.w, quat.x, quat.y, quat.z)}">',
                 f'{pad}  <inertial pos="{f(*inertia.lever)}" mass="{f(inertia.mass)}" '
                 f'fullinertia="{f(ii[0, 0], ii[1, 1], ii[2, 2], ii[0, 1], ii[0, 2], ii[1, 2])}"/>']
        for k, comp in enumerate(c.components):
            i = c.v_slice.start + k
            kind = "hinge" if comp.startswith("r") else "slide"
            lines.append(f'{pad}  <joint name="{c.name}_{comp}" type="{kind}" '
                         f'axis="{axes[comp]}" stiffness="{f(params.k0[i])}" '
                         f'damping="{f(params.c0[i])}" limited="false"/>')
        for ch in children.get(jid, []):
            lines += body(ch, depth + 1)
        lines.append(f"{pad}</body>")
        return lines

    inner = []
    for ch in children.get(1, []):
        inner += body(ch, 2)
    return "\n".join([
        '<mujoco model="pinneck_chain">',
        '  <compiler angle="radian" autolimits="true"/>',
        f'  <option timestep="{timestep!r}" integrator="RK4" gravity="0 0 -9.80665">',
        '    <flag contact="disable" constraint="disable"/>',
        "  </option>",
        "  <worldbody>", *inner, "  </worldbody>", "</mujoco>"])


class MujocoRun:
    """The MuJoCo twin of a pinneck run with a translating torso."""

    def __init__(self, neck, tissue, preload: np.ndarray, timestep: float) -> None:
        import mujoco

        self.mj = mujoco
        self.model = mujoco.MjModel.from_xml_string(build_mjcf(neck, tissue, timestep))
        self.data = mujoco.MjData(self.model)
        self.preload = preload
        self.pulse = HalfSine(PEAK, DURATION)
        self.mass = self.model.body_mass.copy()
        self.head = self.model.body("head").id

    def _control(self, m, d) -> None:  # called at every RK stage with that stage's time
        d.xfrc_applied[:, 0] = -self.mass * self.pulse.acc(d.time)

    def run(self) -> tuple[np.ndarray, float]:
        """Head rotation about Y every DT_OUT, and the wall time [s] of the stepping."""
        mj, m, d = self.mj, self.model, self.data
        mj.mj_resetData(m, d)
        d.qfrc_applied[:] = self.preload
        per_out = round(DT_OUT / m.opt.timestep)
        n_out = round(T_END / DT_OUT) + 1
        out = np.empty(n_out)
        mj.set_mjcb_control(self._control)
        try:
            mj.mj_forward(m, d)
            start = time.perf_counter()
            r0 = d.xmat[self.head].reshape(3, 3).copy()
            out[0] = 0.0
            for k in range(1, n_out):
                for _ in range(per_out):
                    mj.mj_step(m, d)
                rel = d.xmat[self.head].reshape(3, 3) @ r0.T
                out[k] = pin.log3(rel)[1]
            wall = time.perf_counter() - start
        finally:
            mj.set_mjcb_control(None)
        return out, wall


def ours(neck, tissue, motion, **kw):
    opts = IntegrationOptions(t_end=T_END, dt_out=DT_OUT, dt_high_rate=0.0, **kw)
    start = time.perf_counter()
    res = simulate(neck, tissue, motion, options=opts)
    wall = time.perf_counter() - start
    return res["head.rot.y"], wall, res.meta["integration"]


def main(quick: bool = False, repeat: int = 2) -> dict:
    neck = load_model("head_neck")
    tissue = linear_tissue()
    motion = TorsoMotion((HalfSine(PEAK, DURATION), ZeroProfile(), ZeroProfile()))
    preload = NeckSystem(neck, tissue, motion).preload
    ref_ours, w_ref_ours, _ = ours(neck, tissue, motion, method="DOP853", rtol=1e-10,
                                  atol=1e-12)
    ref_dt = 1e-5 if quick else 1e-6
    ref_mj, w_ref_mj = MujocoRun(neck, tissue, preload, ref_dt).run()
    rows, results = [], {"ours": [], "mujoco": []}
    peak = float(np.abs(ref_ours).max())
    settings = [("BDF", r) for r in (1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8)] + [
        ("LSODA", r) for r in (1e-4, 1e-6, 1e-7, 1e-8)] + [
        ("CORE", r) for r in (1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8)]  # compiled core
    for method, rtol in settings:
        best = None
        for _ in range(repeat):
            rot, wall, info = ours(neck, tissue, motion, method=method, rtol=rtol,
                                   atol=rtol * 1e-2)
            if best is None or wall < best[1]:
                best = (rot, wall, info)
        rot, wall, info = best
        err = float(np.abs(rot - ref_ours).max())
        results["ours"].append({"method": method, "rtol": rtol, "wall_s": wall,
                                "err_rad": err, "integration_s": info["wall_time_s"]})
        rows.append(("pinneck", f"{method} rtol {rtol:g}", f"{wall:.3f}",
                     f"{info['wall_time_s']:.3f}", info["nfev"], f"{err:.2e}"))
    for dt in (4e-4, 3e-4, 2e-4, 1e-4, 5e-5):
        try:
            runs = [MujocoRun(neck, tissue, preload, dt).run() for _ in range(repeat)]
        except Exception as exc:  # noqa: BLE001 - report and go on
            rows.append(("MuJoCo", f"RK4 dt {dt:g}", "-", "-", "-", f"failed: {exc}"))
            continue
        rot = runs[0][0]
        wall = min(w for _, w in runs)
        err = float(np.abs(rot - ref_mj).max()) if np.all(np.isfinite(rot)) else np.inf
        results["mujoco"].append({"dt": dt, "wall_s": wall, "err_rad": err,
                                  "integration_s": wall})
        rows.append(("MuJoCo", f"RK4 dt {dt:g}", f"{wall:.3f}", f"{wall:.3f}",
                     f"{4 * round(T_END / dt)}", f"{err:.2e}" if np.isfinite(err) else
                     "unstable"))
    rows.append(("pinneck", "reference DOP853 rtol 1e-10", f"{w_ref_ours:.2f}", "", "", "0"))
    rows.append(("MuJoCo", f"reference RK4 dt {ref_dt:g}", f"{w_ref_mj:.2f}", "", "", "0"))
    print(f"Linear chain, {neck.model.nv - 6} neck DOF, half-sine {PEAK} m/s² x {DURATION} s "
          f"in X, gravity; peak head rotation {peak:.4f} rad")
    print(table(rows, ("engine", "setting", "wall [s]", "integration [s]",
                       "RHS / forward evals", "head rot error [rad]")))
    diff = float(np.abs(ref_ours - ref_mj).max())
    print(f"pinneck reference vs MuJoCo reference: max |Δ head.rot.y| = {diff:.2e} rad "
          f"({diff / peak:.1e} of the peak)")
    print("cheapest setting reaching each accuracy (pinneck: integration only / whole "
          "simulate() with all channels; MuJoCo: stepping + head rotation):")
    for level in (1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 5e-8):
        o = [r for r in results["ours"] if r["err_rad"] <= level]
        m = [r["wall_s"] for r in results["mujoco"] if r["err_rad"] <= level]
        if o and m:
            oi = min(o, key=lambda r: r["integration_s"])
            ow = min(r["wall_s"] for r in o)
            print(f"  error <= {level:g} rad: pinneck {oi['integration_s']:.3f} s "
                  f"({oi['method']} {oi['rtol']:g}) / {ow:.3f} s, MuJoCo {min(m):.3f} s -> "
                  f"pinneck/MuJoCo = {oi['integration_s'] / min(m):.2f} / "
                  f"{ow / min(m):.2f}")
    return {"diff_rad": diff, **results}


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="MuJoCo reference at 10 µs, not 1 µs")
    main(ap.parse_args().quick)
