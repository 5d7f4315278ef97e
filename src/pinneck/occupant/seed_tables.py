"""The seed's Tables 11.1.1 to 11.1.4 and section 11.2.2, and the URDF files made from them.

This module is the one place where the seed's numbers are typed in. The bundled URDFs
(``urdf/head_neck.urdf`` and ``urdf/head_neck_jaw.urdf``) are written from it by::

    python -m pinneck.occupant.seed_tables

and ``tests/test_seed_tables.py`` fails if a shipped URDF drifts from these tables. Users who
want another occupant edit the URDF (or use ``pinneck scale``); they do not edit this module.

Frames: X forward (anterior), Y left, Z up, as in the seed's Figures 11.1.1 and 11.2.1. Every
body's reference point is its joint with the next lower body; in the upright posture all body
frames are parallel to the world frame.

Each 6-DOF connection is written as a chain of six 1-DOF URDF joints through five massless
links: prismatic x, y, z, then revolute z, y, x (the seed's three translations and three
orientation angles, Table 11.2.1, in Pinocchio's ``JointModelTranslation`` +
``JointModelSphericalZYX`` order). :func:`pinneck.occupant.model.load_model` collapses each chain
into one ``JointModelComposite``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

#: Standard gravity [m/s²] (CGPM 1901), used wherever g converts to m/s².
STANDARD_GRAVITY = 9.80665


@dataclass(frozen=True)
class SegmentRow:
    """One body of the seed's Tables 11.1.1 to 11.1.4.

    Attributes:
        name: Body name used in the URDF and in every result channel.
        seed_label: The seed's label (B1...B9).
        mass: Mass [kg] (Table 11.1.1).
        com: Mass-centre position from the body's own reference point [m] (Table 11.1.2).
        ref: Reference-point position from the lower body's reference point [m] (Table 11.1.3).
        inertia: Principal central moments Ixx, Iyy, Izz [kg·m²] (Table 11.1.4, given there in
            1e-3 kg·m²).
    """

    name: str
    seed_label: str
    mass: float
    com: tuple[float, float, float]
    ref: tuple[float, float, float]
    inertia: tuple[float, float, float]


#: The seed's C5 inertia (Ixx = Iyy = 0.20e-3, Izz = 0.41e-3 kg·m²) violates the triangle
#: inequality Ixx + Iyy >= Izz, so no rigid body has it. The shipped model uses Izz = 0.40e-3,
#: the smallest change that makes it physical (-2.4 % on one number), which also matches the
#: thin-disc ratio Izz = Ixx + Iyy of the seed's own C6 and C7 rows.
C5_IZZ_SEED = 0.41e-3
C5_IZZ_CORRECTED = 0.40e-3

SEGMENTS: tuple[SegmentRow, ...] = (
    SegmentRow("torso", "B1", 49.14, (0.0, 0.0, 0.10), (0.0, 0.0, 0.0), (1.243, 1.243, 1.243)),
    SegmentRow("c7", "B2", 0.25, (0.0, 0.0, 0.007), (0.0, 0.0, 0.20), (0.32e-3, 0.32e-3, 0.64e-3)),
    SegmentRow("c6", "B3", 0.25, (0.0, 0.0, 0.007), (0.0, 0.0, 0.015), (0.22e-3, 0.22e-3, 0.44e-3)),
    SegmentRow(
        "c5", "B4", 0.25, (0.0, 0.0, 0.007), (0.0, 0.0, 0.013), (0.20e-3, 0.20e-3, C5_IZZ_CORRECTED)
    ),
    SegmentRow("c4", "B5", 0.25, (0.0, 0.0, 0.007), (0.0, 0.0, 0.013), (0.19e-3, 0.19e-3, 0.37e-3)),
    SegmentRow("c3", "B6", 0.25, (0.0, 0.0, 0.007), (0.0, 0.0, 0.014), (0.18e-3, 0.18e-3, 0.36e-3)),
    SegmentRow("c2", "B7", 0.25, (0.0, 0.0, 0.009), (0.0, 0.0, 0.014), (0.20e-3, 0.20e-3, 0.39e-3)),
    SegmentRow("c1", "B8", 0.25, (0.0, 0.0, 0.009), (0.0, 0.0, 0.017), (0.20e-3, 0.20e-3, 0.39e-3)),
    SegmentRow("head", "B9", 4.38, (0.012, 0.0, 0.07), (0.0, 0.0, 0.018),
               (18.1e-3, 21.5e-3, 14.2e-3)),
)

#: Jaw (B10), seed section 11.2.2: hinge 0.025 m forward of and 0.089 m above the head-neck
#: joint (the head's reference point); mass centre 0.076 m forward of and 0.076 m below the
#: hinge; mass and inertia 1/20 of the head's (4.38 kg / 20 = 0.219 kg). The seed's TMJ force
#: (42.1 N = 0.292 kg x 14.7 g) uses 0.292 kg instead, i.e. 1/15 of the head: see
#: ``JAW_MASS_SEED_FORCE``. Opening is limited to 0 to 30 deg (a tissue stop on ``ry``).
JAW_HINGE = (0.025, 0.0, 0.089)
JAW_COM_FROM_HINGE = (0.076, 0.0, -0.076)
JAW_FRACTION_OF_HEAD = 1.0 / 20.0
JAW_MASS_SEED_FORCE = 0.292
JAW_OPENING_RANGE_DEG = (0.0, 30.0)
#: Radius of the head's display sphere and contact sphere (URDF ``<collision>``, centred at the
#: head's mass centre) [m]: 170 mm across, between the 50th-percentile male head's breadth
#: (about 155 mm) and length (about 195 mm), so its back is 85 mm behind the mass centre.
HEAD_RADIUS = 0.085

#: Order of the six coordinates of a connection in the URDF chain and in q (translations,
#: then the ZYX angles); :mod:`pinneck.occupant.model` checks a URDF against it.
CHAIN_ORDER: tuple[str, ...] = ("x", "y", "z", "rz", "ry", "rx")
_AXES = {"x": "1 0 0", "y": "0 1 0", "z": "0 0 1", "rx": "1 0 0", "ry": "0 1 0", "rz": "0 0 1"}


def connection_name(lower: str, upper: str) -> str:
    """Name of the 6-DOF connection between two bodies, e.g. ``c1_head``."""
    return f"{lower}_{upper}"


def _fmt(values: tuple[float, ...] | list[float]) -> str:
    return " ".join(f"{v:.10g}" for v in values)


def _inertial(mass: float, com: tuple[float, ...], inertia: tuple[float, ...]) -> str:
    ixx, iyy, izz = inertia
    return (
        "    <inertial>\n"
        f'      <origin xyz="{_fmt(com)}" rpy="0 0 0"/>\n'
        f'      <mass value="{mass:.10g}"/>\n'
        f'      <inertia ixx="{ixx:.10g}" ixy="0" ixz="0" iyy="{iyy:.10g}" iyz="0" '
        f'izz="{izz:.10g}"/>\n'
        "    </inertial>\n"
    )


def _visual(mesh: str, xyz: tuple[float, ...], rgba: str) -> str:
    return (
        "    <visual>\n"
        f'      <origin xyz="{_fmt(xyz)}" rpy="0 0 0"/>\n'
        f'      <geometry><mesh filename="meshes/{mesh}.obj"/></geometry>\n'
        f'      <material name="{mesh}"><color rgba="{rgba}"/></material>\n'
        "    </visual>\n"
    )


def _six_dof_chain(lower: str, upper: str, ref: tuple[float, float, float]) -> str:
    name = connection_name(lower, upper)
    parts = []
    parent = lower
    for i, comp in enumerate(CHAIN_ORDER):
        last = i == len(CHAIN_ORDER) - 1
        child = upper if last else f"{name}__{comp}"
        kind = "prismatic" if comp in ("x", "y", "z") else "revolute"
        lim = "0.1" if kind == "prismatic" else f"{math.pi:.10g}"
        origin = ref if i == 0 else (0.0, 0.0, 0.0)
        if not last:
            parts.append(f'  <link name="{child}"/>\n')
        parts.append(
            f'  <joint name="{name}_{comp}" type="{kind}">\n'
            f'    <parent link="{parent}"/>\n    <child link="{child}"/>\n'
            f'    <origin xyz="{_fmt(origin)}" rpy="0 0 0"/>\n'
            f'    <axis xyz="{_AXES[comp]}"/>\n'
            f'    <limit lower="-{lim}" upper="{lim}" effort="1e6" velocity="1e3"/>\n'
            "  </joint>\n"
        )
        parent = child
    return "".join(parts)


_RGBA = {"torso": "0.35 0.45 0.6 1", "vertebra": "0.9 0.85 0.7 1", "head": "0.95 0.75 0.6 1",
         "jaw": "0.85 0.65 0.5 1"}


def urdf_text(*, with_jaw: bool) -> str:
    """Return the URDF of the seed's model (with or without the jaw) as text."""
    name = "head_neck_jaw" if with_jaw else "head_neck"
    out = [
        '<?xml version="1.0"?>\n',
        f"<!-- pinneck {name}: written by `python -m pinneck.occupant.seed_tables` "
        "from the seed's\n"
        "     Tables 11.1.1-11.1.4 (and section 11.2.2 for the jaw). Frame: X forward, Y left,\n"
        "     Z up. Each 6-DOF connection is a chain x, y, z, rz, ry, rx of 1-DOF joints through\n"
        "     massless links; pinneck loads each chain as one Pinocchio composite joint.\n"
        "     C5 Izz corrected from the seed's 0.41e-3 to 0.40e-3 kg m^2 (triangle\n"
        "     inequality). -->\n",
        f'<robot name="{name}">\n',
    ]
    lower = None
    for seg in SEGMENTS:
        if lower is not None:
            out.append(_six_dof_chain(lower, seg.name, seg.ref))
        if seg.name == "torso":
            vis = _visual("torso", (0.0, 0.0, -0.005), _RGBA["torso"])
        elif seg.name == "head":
            vis = _visual("head", seg.com, _RGBA["head"]) + (
                "    <collision>\n"
                f'      <origin xyz="{_fmt(seg.com)}" rpy="0 0 0"/>\n'
                f'      <geometry><sphere radius="{HEAD_RADIUS:.10g}"/></geometry>\n'
                "    </collision>\n")
        else:
            vis = _visual("vertebra", (0.0, 0.0, seg.com[2]), _RGBA["vertebra"])
        out.append(f'  <link name="{seg.name}">\n{_inertial(seg.mass, seg.com, seg.inertia)}'
                   f"{vis}  </link>\n")
        lower = seg.name
    if with_jaw:
        head = SEGMENTS[-1]
        mass = head.mass * JAW_FRACTION_OF_HEAD
        inertia = tuple(i * JAW_FRACTION_OF_HEAD for i in head.inertia)
        lo, hi = (math.radians(a) for a in JAW_OPENING_RANGE_DEG)
        out.append(
            '  <joint name="head_jaw" type="revolute">\n'
            '    <parent link="head"/>\n    <child link="jaw"/>\n'
            f'    <origin xyz="{_fmt(JAW_HINGE)}" rpy="0 0 0"/>\n'
            '    <axis xyz="0 1 0"/>\n'
            f'    <limit lower="{lo:.10g}" upper="{hi:.10g}" effort="1e6" velocity="1e3"/>\n'
            "  </joint>\n"
            f'  <link name="jaw">\n{_inertial(mass, JAW_COM_FROM_HINGE, inertia)}'
            f'{_visual("jaw", (0.0, 0.0, 0.0), _RGBA["jaw"])}  </link>\n'
        )
    out.append("</robot>\n")
    return "".join(out)


def _elliptic_prism(a: float, b: float, z0: float, z1: float, a1: float | None = None,
                    b1: float | None = None, n: int = 32) -> tuple[list, list]:
    """Vertices and faces of an elliptic cylinder (or frustum when a1, b1 are given)."""
    a1 = a if a1 is None else a1
    b1 = b if b1 is None else b1
    verts = []
    for z, sa, sb in ((z0, a, b), (z1, a1, b1)):
        for k in range(n):
            t = 2 * math.pi * k / n
            verts.append((sa * math.cos(t), sb * math.sin(t), z))
    verts += [(0.0, 0.0, z0), (0.0, 0.0, z1)]
    faces = []
    for k in range(n):
        k1 = (k + 1) % n
        faces += [(k, k1, n + k1), (k, n + k1, n + k)]
        faces += [(2 * n, k1, k), (2 * n + 1, n + k, n + k1)]
    return verts, faces


def _sphere(r: float, n: int = 16) -> tuple[list, list]:
    verts = [(0.0, 0.0, r)]
    for i in range(1, n):
        phi = math.pi * i / n
        for k in range(2 * n):
            t = math.pi * k / n
            verts.append((r * math.sin(phi) * math.cos(t), r * math.sin(phi) * math.sin(t),
                          r * math.cos(phi)))
    verts.append((0.0, 0.0, -r))
    faces = []
    m = 2 * n
    for k in range(m):
        faces.append((0, 1 + k, 1 + (k + 1) % m))
    for i in range(n - 2):
        for k in range(m):
            a, b = 1 + i * m + k, 1 + i * m + (k + 1) % m
            faces += [(a, a + m, b), (b, a + m, b + m)]
    last = len(verts) - 1
    base = 1 + (n - 2) * m
    for k in range(m):
        faces.append((base + k, last, base + (k + 1) % m))
    return verts, faces


def _jaw_frustum() -> tuple[list, list]:
    """Frustum of an elliptic cone from the hinge toward the chin (seed Figure 11.2.2)."""
    verts, faces = _elliptic_prism(0.045, 0.02, 0.0, 0.15, a1=0.02, b1=0.012)
    # Lay its axis along the hinge-to-mass-centre direction (forward and down, 45 deg).
    c = s = math.sqrt(0.5)
    rotated = [(z * c + x * s, y, -z * s + x * c) for x, y, z in verts]
    return rotated, faces


def mesh_objs() -> dict[str, str]:
    """Return the display meshes (seed 11.2.1) as OBJ texts keyed by name."""
    shapes = {
        "torso": _elliptic_prism(0.10, 0.17, -0.20, 0.19),
        "vertebra": _elliptic_prism(0.022, 0.032, -0.005, 0.005),
        "head": _sphere(HEAD_RADIUS),
        "jaw": _jaw_frustum(),
    }
    out = {}
    for name, (verts, faces) in shapes.items():
        lines = [f"# pinneck display mesh '{name}', metres "
                 "(python -m pinneck.occupant.seed_tables)"]
        lines += [f"v {x:.6f} {y:.6f} {z:.6f}" for x, y, z in verts]
        lines += [f"f {a + 1} {b + 1} {c + 1}" for a, b, c in faces]
        out[name] = "\n".join(lines) + "\n"
    return out


def write_bundled(directory: Path) -> list[Path]:
    """Write both URDFs and their meshes into ``directory``; return the paths written."""
    directory.mkdir(parents=True, exist_ok=True)
    (directory / "meshes").mkdir(exist_ok=True)
    written = []
    for with_jaw, fname in ((False, "head_neck.urdf"), (True, "head_neck_jaw.urdf")):
        path = directory / fname
        path.write_text(urdf_text(with_jaw=with_jaw))
        written.append(path)
    for name, text in mesh_objs().items():
        path = directory / "meshes" / f"{name}.obj"
        path.write_text(text)
        written.append(path)
    return written


if __name__ == "__main__":  # pragma: no cover
    import pinneck

    here = Path(pinneck.__file__).resolve().parent / "data" / "urdf"  # wherever this module is
    for p in write_bundled(here):
        print(p)
