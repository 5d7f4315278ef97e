"""Load a pinneck URDF into a Pinocchio model with one composite joint per 6-DOF connection.

The URDF (see :mod:`pinneck.occupant.seed_tables`) writes each connection as a chain of 1-DOF joints
``<name>_x, _y, _z`` (prismatic) and ``<name>_rz, _ry, _rx`` (revolute) through massless links.
:func:`load_model` collapses every chain into one ``JointModelComposite`` (translation, then
ZYX angles), so the tissue law acts on the seed's own coordinates and the neck's q is a plain
vector (nq == nv). The torso is a free flyer whose motion is prescribed (see
:mod:`pinneck.physics.excitation`). Fixed URDF joints (e.g. a helmet) are merged into their parent
body. Revolute joints (the jaw hinge) stay 1-DOF joints.
"""

from __future__ import annotations

from dataclasses import dataclass
from importlib.resources import files
from pathlib import Path

import numpy as np
import pinocchio as pin

from pinneck.checks.files import path_of
from pinneck.checks.urdf import read_urdf_tree
from pinneck.checks.urdf_tree import Joint, Link
from pinneck.exceptions import ImpossibleInertiaError, InputError, ModelError, NotFoundError
from pinneck.occupant.model_check import check_inertia
from pinneck.occupant.seed_tables import CHAIN_ORDER  # the URDF chain's component order

#: All component names as users write them (tissue files, locking options, channels).
COMPONENTS: tuple[str, ...] = ("x", "y", "z", "rx", "ry", "rz")
_AXIS_OF = {"x": 0, "y": 1, "z": 2, "rx": 0, "ry": 1, "rz": 2}
_ONE_DOF = {
    "x": pin.JointModelPX, "y": pin.JointModelPY, "z": pin.JointModelPZ,
    "rx": pin.JointModelRX, "ry": pin.JointModelRY, "rz": pin.JointModelRZ,
}
#: Named locking presets (``lock = "plane"`` in a scenario): seed 11.2.2 restricts motion to
#: the X-Z plane, which locks Y translation and the X and Z rotations.
LOCK_PRESETS: dict[str, frozenset[str]] = {
    "none": frozenset(),
    "plane": frozenset({"y", "rx", "rz"}),
    "translations": frozenset({"x", "y", "z"}),
    "plane+translations": frozenset({"x", "y", "z", "rx", "rz"}),
}


@dataclass(frozen=True)
class Connection:
    """One joint of the chain between a lower and an upper body.

    Attributes:
        name: Connection name (``c1_head``), the key of tissue files and joint channels.
        parent: Lower body name.
        child: Upper body name.
        joint_id: Pinocchio joint index.
        components: Free components, in q order (subset of ``CHAIN_ORDER``).
        v_slice: Slice of the neck velocity vector (v without the torso's 6) for this joint.
    """

    name: str
    parent: str
    child: str
    joint_id: int
    components: tuple[str, ...]
    v_slice: slice


@dataclass(frozen=True)
class Body:
    """A rigid body (URDF link with mass), possibly carrying merged fixed links.

    Attributes:
        name: Link name.
        frame_id: Pinocchio frame at the body's reference point.
        com_frame_id: Pinocchio frame at the body's own mass centre.
        com_local: Mass centre in the body frame [m].
        mass: Mass [kg].
    """

    name: str
    frame_id: int
    com_frame_id: int
    com_local: tuple[float, float, float]
    mass: float


@dataclass(frozen=True)
class NeckModel:
    """A loaded model: the Pinocchio model plus pinneck's naming of its parts.

    Attributes:
        model: Pinocchio model; joint 1 is the torso's free flyer.
        urdf_path: The URDF file it came from.
        name: Model name (the URDF robot name).
        bodies: Bodies, torso first.
        connections: Jointed connections (not the free flyer), in q order.
        points: Named points (``t1``, ``oc``, ``tmj``) as frame ids.
        locked: Components locked at zero in every connection.
    """

    model: pin.Model
    urdf_path: Path
    name: str
    bodies: tuple[Body, ...]
    connections: tuple[Connection, ...]
    points: dict[str, int]
    locked: frozenset[str]

    @property
    def nv_neck(self) -> int:
        """Number of integrated (non-prescribed) coordinates; equals their nq."""
        return self.model.nv - 6

    def connection(self, name: str) -> Connection:
        """Return the connection called ``name``; raise NotFoundError listing the others."""
        for c in self.connections:
            if c.name == name:
                return c
        raise NotFoundError("joint", name, [c.name for c in self.connections])

    def body(self, name: str) -> Body:
        """Return the body called ``name``; raise NotFoundError listing the others."""
        for b in self.bodies:
            if b.name == name:
                return b
        raise NotFoundError("body", name, [b.name for b in self.bodies])

    def coordinate_names(self) -> list[str]:
        """Names ``<joint>.<component>`` of the neck coordinates, in v order."""
        return [f"{c.name}.{k}" for c in self.connections for k in c.components]


def bundled_models() -> list[str]:
    """Names of the URDF models shipped with pinneck."""
    root = files("pinneck") / "data" / "urdf"
    return sorted(p.name[:-5] for p in root.iterdir() if p.name.endswith(".urdf"))


def resolve_urdf(name_or_path: str | Path) -> Path:
    """Return the URDF path for a bundled model name (``head_neck``) or a file path."""
    p = path_of("model", "urdf", name_or_path, "a bundled model name or a .urdf path")
    if p.suffix == ".urdf" or p.exists():
        if not p.is_file():
            raise InputError("model", "urdf", str(p), "an existing .urdf file or a bundled name: "
                             + ", ".join(bundled_models()))
        return p.resolve()
    bundled = Path(str(files("pinneck") / "data" / "urdf" / f"{name_or_path}.urdf"))
    if not bundled.is_file():
        raise NotFoundError("bundled model", str(name_or_path), bundled_models())
    return bundled


def parse_lock(lock: str | set[str] | frozenset[str] | list[str] | tuple[str, ...] | None,
               *, source: str = "lock") -> frozenset[str]:
    """Turn a locking option (a preset name or a set of components) into a component set."""
    if lock is None:
        return frozenset()
    if isinstance(lock, str):
        if lock not in LOCK_PRESETS:
            raise InputError(source, "lock", lock,
                             "one of " + ", ".join(LOCK_PRESETS) + " or a list of components")
        return LOCK_PRESETS[lock]
    if not isinstance(lock, set | frozenset | list | tuple) or not all(
            isinstance(c, str) for c in lock):
        raise InputError(source, "lock", lock, "one of " + ", ".join(LOCK_PRESETS)
                         + " or a list of components among " + ", ".join(COMPONENTS))
    out = frozenset(lock)
    bad = sorted(out - set(COMPONENTS))
    if bad:
        raise InputError(source, "lock", bad, "components among " + ", ".join(COMPONENTS))
    return out


def _se3(matrix: np.ndarray | None) -> pin.SE3:
    if matrix is None:
        return pin.SE3.Identity()
    m = np.asarray(matrix, dtype=float)
    return pin.SE3(m[:3, :3].copy(), m[:3, 3].copy())


def _component_of(joint: Joint, path: Path) -> str:
    axis = np.asarray(joint.axis if joint.axis is not None else (1.0, 0.0, 0.0), dtype=float)
    prefix = "" if joint.type == "prismatic" else "r"
    for i, letter in enumerate("xyz"):
        unit = np.zeros(3)
        unit[i] = 1.0
        if np.allclose(axis, unit, atol=1e-12):
            return prefix + letter
    raise ModelError(path, joint.name, f"axis {axis.tolist()} is not a unit X, Y or Z axis; "
                     "pinneck joints must move along or about the parent's X, Y or Z")


def _inertia_of(link: Link, path: Path) -> pin.Inertia:
    inertial = link.inertial
    origin = _se3(inertial.origin)
    check_inertia(path, link.name, float(inertial.mass), np.asarray(inertial.inertia, float))
    rot_inertia = origin.rotation @ np.asarray(inertial.inertia, float) @ origin.rotation.T
    return pin.Inertia(float(inertial.mass), origin.translation.copy(), rot_inertia)


def load_model(name_or_path: str | Path = "head_neck", *,
               lock: str | set[str] | frozenset[str] | list[str] | None = None) -> NeckModel:
    """Load a URDF as a Pinocchio model with one composite joint per 6-DOF connection.

    Args:
        name_or_path: Bundled model name (see :func:`bundled_models`) or URDF file path.
        lock: Components held at zero in every connection: a preset (``"plane"``: motion in the
            X-Z plane, seed 11.2.2; ``"translations"``) or a set of component names.

    Returns:
        The loaded model.

    Raises:
        ModelError: The URDF's structure is not a pinneck chain (the message names the joint).
        ImpossibleInertiaError: A link's inertia cannot belong to a rigid body.
        NotFoundError: An unknown bundled model name.
    """
    path = resolve_urdf(name_or_path)
    locked = parse_lock(lock)
    urdf = read_urdf_tree(path)
    massive = {n for n, link in urdf.link_map.items() if link.inertial is not None
               and link.inertial.mass is not None and link.inertial.mass > 0}
    for name, link in urdf.link_map.items():
        if link.inertial is not None and name not in massive:
            check_inertia(path, name, float(link.inertial.mass or 0.0),
                          np.asarray(link.inertial.inertia, float))
    children: dict[str, list[Joint]] = {}
    has_parent = set()
    for j in urdf.robot.joints:
        children.setdefault(j.parent, []).append(j)
        has_parent.add(j.child)
    roots = [n for n in urdf.link_map if n not in has_parent]
    if len(roots) != 1 or roots[0] not in massive:
        raise ModelError(path, None, f"needs exactly one root link with mass (the torso); "
                         f"found roots {roots}")
    model = pin.Model()
    model.name = urdf.robot.name
    root = roots[0]
    root_id = model.addJoint(0, pin.JointModelFreeFlyer(), pin.SE3.Identity(), f"{root}_free")
    bodies: list[Body] = []
    connections: list[Connection] = []
    v_next = 0

    def add_body(link_name: str, joint_id: int, placement: pin.SE3, parent_frame: int) -> int:
        inertia = _inertia_of(urdf.link_map[link_name], path)
        model.appendBodyToJoint(joint_id, inertia, placement)
        fid = model.addFrame(pin.Frame(link_name, joint_id, parent_frame, placement,
                                       pin.FrameType.BODY))
        com = placement * pin.SE3(np.eye(3), inertia.lever)
        cid = model.addFrame(pin.Frame(f"{link_name}.com", joint_id, fid, com,
                                       pin.FrameType.OP_FRAME))
        lx, ly, lz = (float(x) for x in inertia.lever)
        bodies.append(Body(link_name, fid, cid, (lx, ly, lz), float(inertia.mass)))
        return fid

    def walk(link_name: str, joint_id: int, placement: pin.SE3, frame_id: int) -> None:
        nonlocal v_next
        for j in children.get(link_name, []):
            if j.type == "fixed":
                child_placement = placement * _se3(j.origin)
                if j.child in massive:
                    fid = add_body(j.child, joint_id, child_placement, frame_id)
                else:
                    fid = model.addFrame(pin.Frame(j.child, joint_id, frame_id, child_placement,
                                                   pin.FrameType.BODY))
                walk(j.child, joint_id, child_placement, fid)
                continue
            chain, comps = [j], []
            while True:
                last = chain[-1]
                if last.type not in ("prismatic", "revolute", "continuous"):
                    raise ModelError(path, last.name, f"joint type '{last.type}' is not "
                                     "supported; use prismatic, revolute or fixed")
                comps.append(_component_of(last, path))
                if last.child in massive:
                    break
                nxt = children.get(last.child, [])
                if len(nxt) != 1:
                    raise ModelError(path, last.child, "a massless link inside a joint chain "
                                     f"must have exactly one child joint, found {len(nxt)}")
                if not np.allclose(_se3(nxt[0].origin).homogeneous, np.eye(4), atol=1e-12):
                    raise ModelError(path, nxt[0].name, "joints after the first in a 6-DOF "
                                     "chain must have an identity <origin>")
                chain.append(nxt[0])
            order = [CHAIN_ORDER.index(c) for c in comps]
            if order != sorted(set(order)):
                raise ModelError(path, chain[0].name, f"chain components {comps} are not in "
                                 f"the order {list(CHAIN_ORDER)} (translation, then ZYX angles)")
            if len(chain) == 1:
                cname = j.name
            else:
                cname = j.name[: -(len(comps[0]) + 1)]
                for jj, cc in zip(chain, comps, strict=True):
                    if jj.name != f"{cname}_{cc}":
                        raise ModelError(path, jj.name, f"expected the name '{cname}_{cc}' "
                                         "(chain joints are named <connection>_<component>)")
            free = tuple(c for c in comps if c not in locked)
            child = chain[-1].child
            joint_placement = placement * _se3(j.origin)
            if not free:
                fid = add_body(child, joint_id, joint_placement, frame_id)
                walk(child, joint_id, joint_placement, fid)
                continue
            if free == CHAIN_ORDER:
                jm = pin.JointModelComposite(2)
                jm.addJoint(pin.JointModelTranslation())
                jm.addJoint(pin.JointModelSphericalZYX())
            elif len(free) == 1:
                jm = _ONE_DOF[free[0]]()
            else:
                jm = pin.JointModelComposite(len(free))
                for c in free:
                    jm.addJoint(_ONE_DOF[c]())
            jid = model.addJoint(joint_id, jm, joint_placement, cname)
            connections.append(Connection(cname, link_name, child, jid, free,
                                          slice(v_next, v_next + len(free))))
            v_next += len(free)
            fid = add_body(child, jid, pin.SE3.Identity(), frame_id)
            walk(child, jid, pin.SE3.Identity(), fid)

    root_frame = add_body(root, root_id, pin.SE3.Identity(), 0)
    walk(root, root_id, pin.SE3.Identity(), root_frame)
    if model.nv - 6 != v_next:  # pragma: no cover - internal consistency
        raise ModelError(path, None, "internal error: coordinate count mismatch")
    points = _named_points(model, connections)
    return NeckModel(model, path, urdf.robot.name, tuple(bodies), tuple(connections), points,
                     locked)


def _named_points(model: pin.Model, connections: list[Connection]) -> dict[str, int]:
    """Frames for the points injury criteria need: T1, occipital condyle, TMJ."""
    wanted = {("torso", "c7"): "t1", ("c1", "head"): "oc", ("head", "jaw"): "tmj"}
    points = {}
    for c in connections:
        label = wanted.get((c.parent, c.child))
        if label is None:
            continue
        parent_joint = model.parents[c.joint_id]
        placement = model.jointPlacements[c.joint_id]
        points[label] = model.addFrame(pin.Frame(label, parent_joint, 0, placement,
                                                 pin.FrameType.OP_FRAME))
    return points


__all__ = [
    "CHAIN_ORDER", "COMPONENTS", "LOCK_PRESETS", "Body", "Connection", "ImpossibleInertiaError",
    "NeckModel", "bundled_models", "load_model", "parse_lock", "resolve_urdf",
]


def chain_equivalent(neck: NeckModel) -> pin.Model:
    """The same multibody system with every composite split into a chain of 1-DOF joints.

    The q and v layouts are identical to ``neck.model``'s (same order of coordinates), and so
    are the mass matrix and the dynamics. Pinocchio's RNEA derivatives are exact for 1-DOF
    joints but not for the configuration-dependent ZYX joint inside a composite (measured: a
    100 % error on some entries of dtau/dq), so the analytic Jacobian uses this model.
    """
    src = neck.model
    by_joint = {c.joint_id: c for c in neck.connections}
    out = pin.Model()
    out.name = src.name + "_chain"
    new_id = {0: 0}
    for jid in range(1, src.njoints):
        parent = new_id[src.parents[jid]]
        placement = src.jointPlacements[jid]
        conn = by_joint.get(jid)
        if conn is None:  # the free flyer or a plain 1-DOF joint: copy as is
            cur = out.addJoint(parent, src.joints[jid], placement, src.names[jid])
        else:
            cur = parent
            for k, comp in enumerate(conn.components):
                cur = out.addJoint(cur, _ONE_DOF[comp](), placement if k == 0 else
                                   pin.SE3.Identity(), f"{conn.name}_{comp}")
        out.appendBodyToJoint(cur, src.inertias[jid], pin.SE3.Identity())
        new_id[jid] = cur
    out.gravity = src.gravity
    return out
