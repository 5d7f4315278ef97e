"""A synthetic results folder: a plausible flexion motion, no simulator needed.

Used by the viz tests, ``viz/replay_demo.py`` and the docs. The motion is kinematic: every
neck level flexes about Y by a share of a smooth head flexion history, with a little forward
shear; the torso moves forward and flexes slightly. Poses come from yourdfpy forward kinematics
of the bundled URDF; velocities and accelerations are finite differences. Joint loads are a
made-up spring-damper law. None of this is a dynamics result: ``meta.json`` says so.
"""

from __future__ import annotations

import shutil
import warnings
from importlib import resources
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation

from pinneck.apps.viz.results import JOINT_ORDER
from pinneck.io.fileio import atomic_write_text
from pinneck.io.records import RunMeta
from pinneck.io.results import INJURY_FILE, Result, write_injury
from pinneck.occupant.model import COMPONENTS

#: Share of the head flexion taken by each level (sums to 1).
FLEXION_SHARE: dict[str, float] = {
    "torso_c7": 0.10, "c7_c6": 0.10, "c6_c5": 0.12, "c5_c4": 0.13,
    "c4_c3": 0.13, "c3_c2": 0.12, "c2_c1": 0.10, "c1_head": 0.20,
}

_HELMET = """  <link name="helmet">
    <inertial>
      <origin xyz="0.012 0 0.075" rpy="0 0 0"/>
      <mass value="1.4"/>
      <inertia ixx="0.012" ixy="0" ixz="0" iyy="0.012" iyz="0" izz="0.012"/>
    </inertial>
    <visual>
      <origin xyz="0.012 0 0.09" rpy="0 0 0"/>
      <geometry><sphere radius="0.125"/></geometry>
      <material name="helmet"><color rgba="0.15 0.2 0.3 0.55"/></material>
    </visual>
  </link>
  <joint name="head_helmet" type="fixed">
    <parent link="head"/>
    <child link="helmet"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
"""


def _profile(t: np.ndarray, onset: float = 0.05, width: float = 0.23) -> np.ndarray:
    """Smooth bump from 0 to 1 and back, peak at ``onset + width / 2`` [s]."""
    return np.sin(np.pi * np.clip((t - onset) / width, 0.0, 1.0)) ** 2


def _copy_model(directory: Path, model: str, helmet: bool) -> Path:
    data = resources.files("pinneck") / "data" / "urdf"
    text = (data / f"{model}.urdf").read_text(encoding="utf-8")
    if helmet:
        text = text.replace("</robot>", _HELMET + "</robot>")
    meshes = directory / "meshes"
    meshes.mkdir(parents=True, exist_ok=True)
    for mesh in (data / "meshes").iterdir():
        if mesh.name.endswith(".obj"):
            shutil.copyfile(str(mesh), meshes / mesh.name)
    return atomic_write_text(directory / "model.urdf", text)


def _forward_kinematics(urdf: object, cfg: dict[str, np.ndarray], root: np.ndarray
                        ) -> dict[str, np.ndarray]:
    """World poses (n, 4, 4) of every link, vectorised over time (yourdfpy per step is slow)."""
    poses = {urdf.base_link: root}  # type: ignore[attr-defined]
    pending = list(urdf.robot.joints)  # type: ignore[attr-defined]
    while pending:
        joint = pending.pop(0)
        if joint.parent not in poses:
            pending.append(joint)
            continue
        n = len(root)
        motion = np.tile(np.eye(4), (n, 1, 1))
        value = cfg.get(joint.name, np.zeros(n))
        axis = np.asarray(joint.axis if joint.axis is not None else (1.0, 0.0, 0.0), dtype=float)
        if joint.type == "prismatic":
            motion[:, :3, 3] = np.outer(value, axis)
        elif joint.type in ("revolute", "continuous"):
            motion[:, :3, :3] = Rotation.from_rotvec(np.outer(value, axis)).as_matrix()
        origin = np.eye(4) if joint.origin is None else np.asarray(joint.origin, dtype=float)
        poses[joint.child] = poses[joint.parent] @ origin @ motion
    return poses


def write_demo_run(
    directory: str | Path,
    model: str = "head_neck",
    duration: float = 0.3,
    dt: float = 0.001,
    flexion_deg: float = 85.0,
    helmet: bool = False,
    nbdl_subject: str | None = None,
    injury: bool = False,
) -> Path:
    """Write a synthetic results folder.

    Args:
        directory: Folder to create (or fill).
        model: Bundled URDF, ``"head_neck"`` or ``"head_neck_jaw"``.
        duration: Simulated time [s].
        dt: Sample spacing [s].
        flexion_deg: Peak head flexion relative to the torso [deg].
        helmet: Add a helmet link (sphere) fixed to the head, with channels.
        nbdl_subject: Bundled NBDL subject (``"1635"``) to copy as ``nbdl_subject.csv`` and name
            in ``meta.json`` as an NBDL excitation.
        injury: Also write ``injury.json`` (the criteria of the made-up channels).

    Returns:
        The folder.
    """
    from pinneck.checks.urdf import read_urdf_file

    folder = Path(directory)
    urdf_path = _copy_model(folder, model, helmet)
    urdf = read_urdf_file(urdf_path, scene_graph=True)
    t = np.arange(int(round(duration / dt)) + 1) * dt
    s = _profile(t)
    theta = np.radians(flexion_deg) * s
    torso_x = 0.06 * _profile(t, 0.03, 0.25)
    torso_ry = np.radians(12.0) * _profile(t, 0.06, 0.25)
    bodies = [ln.name for ln in urdf.robot.links if ln.inertial is not None]
    com = {b: np.asarray(urdf.link_map[b].inertial.origin)[:3, 3] for b in bodies}
    levels = [j for j in JOINT_ORDER if f"{j}_ry" in urdf.joint_map]
    q = {j: np.zeros((len(t), 6)) for j in levels}
    for j in levels:
        q[j][:, 4] = FLEXION_SHARE.get(j, 0.0) * theta
        q[j][:, 0] = 0.002 * s
    jaw = "head_jaw" in urdf.joint_map
    if jaw:
        q["head_jaw"] = np.zeros((len(t), 6))
        q["head_jaw"][:, 4] = np.radians(6.0) * _profile(t, 0.08, 0.2)
    cols: dict[str, np.ndarray] = {"time_s": t}
    cfg = {f"{j}_{axis}": q[j][:, k] for j in levels for k, axis in enumerate(COMPONENTS)}
    if jaw:
        cfg["head_jaw"] = q["head_jaw"][:, 4]
    torso = np.tile(np.eye(4), (len(t), 1, 1))
    torso[:, :3, :3] = Rotation.from_rotvec(np.outer(torso_ry, [0.0, 1.0, 0.0])).as_matrix()
    torso[:, 0, 3] = torso_x
    poses = _forward_kinematics(urdf, cfg, torso)
    pos = {b: np.einsum("nij,j->ni", poses[b][:, :3, :3], com[b]) + poses[b][:, :3, 3]
           for b in bodies}
    rot = {b: Rotation.from_matrix(poses[b][:, :3, :3]).as_rotvec() for b in bodies}
    points = {"t1": poses["torso_c7__x"][:, :3, 3], "oc": poses["c1_head__x"][:, :3, 3]}

    def put(name: str, quantity: str, values: np.ndarray, axes: tuple[str, ...] = ("x", "y", "z")):
        for k, axis in enumerate(axes):
            cols[f"{name}.{quantity}.{axis}"] = values[:, k]

    def diff(x: np.ndarray) -> np.ndarray:
        return np.gradient(x, t, axis=0)

    for b in bodies:
        vel, angvel = diff(pos[b]), diff(rot[b])  # planar motion: angvel = d(rotvec)/dt
        put(b, "pos", pos[b]), put(b, "vel", vel), put(b, "acc", diff(vel))
        put(b, "rot", rot[b]), put(b, "angvel", angvel), put(b, "angacc", diff(angvel))
    for name, p in points.items():
        vel = diff(p)
        put(name, "pos", p), put(name, "vel", vel), put(name, "acc", diff(vel))
    for j, qj in q.items():
        qd = diff(qj)
        put(j, "q", qj, COMPONENTS), put(j, "qd", qd, COMPONENTS)
        force = np.column_stack([-4e4 * qj[:, 0], np.zeros(len(t)), -45.0 + 300.0 * s])
        put(j, "force", force)
        put(j, "moment", -(12.0 * qj[:, 3:] + 0.3 * qd[:, 3:]))
    put("head_rel_torso", "rot", rot["head"] - rot["torso"])
    excitation: dict = {"kind": "synthetic", "description": "kinematic flexion, not dynamics"}
    subject_file = None
    if nbdl_subject is not None:
        subject_file = f"subject-{nbdl_subject}.csv"
        src = resources.files("pinneck") / "data" / "nbdl" / subject_file
        atomic_write_text(folder / "nbdl_subject.csv", src.read_text(encoding="utf-8"))
        excitation = {"kind": "nbdl", "note": "synthetic motion"}
    meta = RunMeta(
        pinneck_version="synthetic",
        model={"name": urdf.robot.name, "bodies": bodies, "urdf": "model.urdf"},
        excitation=excitation, subject_file=subject_file, synthetic=True,
        integration={"method": "none (synthetic)", "dt_s": dt, "t_end_s": float(t[-1]),
                     "wall_time_s": 0.0})
    time = cols.pop("time_s")
    result = Result(time, cols, meta, urdf_path)
    result.save(folder)
    if injury:
        from pinneck.analysis.injury import evaluate

        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # a coarse synthetic run: filters skipped
            write_injury(evaluate(result), folder / INJURY_FILE)
    return folder
