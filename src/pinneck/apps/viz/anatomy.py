"""Anatomical shapes of the model's bodies, made in code at the model's own dimensions.

Every size comes from the simulated URDF (so from the seed's Tables 11.1.1 to 11.1.4 through
:mod:`pinneck.occupant.seed_tables`, and scaled with the occupant by ``pinneck scale``):

* head: the solid ellipsoid of the head's mass and principal inertia (semi-axes
  ``a² = 5 (Iyy + Izz - Ixx) / 2m`` and so on: 100 x 79 x 120 mm for the seed's head), centred
  at its mass centre, shaped into a skull base level with the occipital condyles (at the
  head's reference point, the C1-head joint), with a nose, eyes and ears so that the face
  reads at a glance; on the jaw model the lower face is the mandible, hinged where the URDF
  puts the jaw joint, its chin at 1.25 times the jaw's mass-centre offset;
* vertebrae C1 to C7: body height 0.7 x the level spacing (Table 11.1.3); width, depth and
  spinous-process length are typical adult proportions (body about 16 mm deep and 17 to 23 mm
  wide, spinous processes 22 to 40 mm long, longest at C7) multiplied by the ratio of the
  model's level spacing to the seed's, so a scaled occupant gets scaled vertebrae; C1 is a ring
  with lateral masses, C2 carries the dens;
* torso: shoulders as wide as the side of the cube of the torso's (isotropic) inertia
  (0.39 m for the seed, the biacromial breadth of a mid-size male), depth 0.55 of that, its top
  at T1;
* the neck's soft tissue (:func:`neck_rings`), translucent, through rings at the joints of the
  radius of the thin disc of each vertebra's mass and axial inertia (``r² = 2 Izz / m``: 72 mm
  at C7 to 54 mm at C3; the seed's "vertebrae" weigh what such slices of tissue weigh);
* intervertebral discs at every joint between two vertebrae (and T1-C7): the parts that
  :mod:`pinneck.apps.viz.loads` colours by load;
* the helmet, when the URDF has a visual named ``helmet``: a shell of that sphere's radius, cut
  at the brow and above the ears.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pinneck.apps.viz.mesh import Mesh, ellipsoid, parametric, smooth_path, smoothstep, tube
from pinneck.apps.viz.urdf_visuals import ModelVisuals
from pinneck.occupant.seed_tables import SEGMENTS

SKIN = (0.93, 0.76, 0.64, 1.0)
NECK = (0.93, 0.7, 0.58, 0.2)
BONE = (0.91, 0.87, 0.77, 1.0)
DISC = (0.62, 0.66, 0.72, 1.0)
EYE = (0.12, 0.12, 0.16, 1.0)
GARMENT = (0.36, 0.45, 0.58, 1.0)
HELMET = (0.25, 0.27, 0.3, 0.9)
#: Vertebra proportions at the seed's size [m]: body width, body depth, spinous-process length.
VERTEBRA_MM: dict[str, tuple[float, float, float]] = {
    "c1": (0.0, 0.0, 0.010), "c2": (0.016, 0.016, 0.030), "c3": (0.017, 0.016, 0.022),
    "c4": (0.018, 0.016, 0.024), "c5": (0.019, 0.016, 0.026), "c6": (0.021, 0.016, 0.031),
    "c7": (0.023, 0.016, 0.040),
}
_SEED_REF_Z = {s.name: s.ref[2] for s in SEGMENTS}
_ORDER = ("torso", "c7", "c6", "c5", "c4", "c3", "c2", "c1", "head")


@dataclass(frozen=True)
class Part:
    """One drawn piece of a body.

    Attributes:
        link: Link it moves with.
        name: Short name (``"skull"``, ``"disc"``, ``"eye_left"``...).
        mesh: The surface in the link frame [m].
        rgba: Colour (0 to 1).
        joint: The joint whose load colours it (discs, condyles), or ``""``.
        head: It is head skin (coloured by the head's resultant acceleration).
    """

    link: str
    name: str
    mesh: Mesh
    rgba: tuple[float, float, float, float]
    joint: str = ""
    head: bool = False


def _spacing(model: ModelVisuals, link: str) -> tuple[float, float]:
    """Distance from a body's reference point to the next body's [m], and model/seed ratio."""
    above = _ORDER[_ORDER.index(link) + 1]
    if above not in model.rest or link not in model.rest:
        return _SEED_REF_Z.get(above, 0.015), 1.0
    gap = float(np.linalg.norm(model.rest[above][:3, 3] - model.rest[link][:3, 3]))
    return gap, gap / _SEED_REF_Z[above]


def head_semi_axes(mass: float, inertia: np.ndarray) -> np.ndarray:
    """Semi-axes along x, y, z [m] of the uniform solid ellipsoid of this mass and inertia."""
    ixx, iyy, izz = np.diag(inertia)
    sq = 5.0 / (2.0 * mass) * np.array([iyy + izz - ixx, ixx + izz - iyy, ixx + iyy - izz])
    return np.sqrt(np.maximum(sq, 1e-6))


def _skull_point(centre: np.ndarray, axes: np.ndarray, u: np.ndarray, v: np.ndarray
                 ) -> np.ndarray:
    """The head surface without a jaw: face, nose and brow, skull base level with the condyles."""
    a, b, c = axes
    dx, dy, dz = np.sin(v) * np.cos(u), np.sin(v) * np.sin(u), -np.cos(v)
    front = np.maximum(dx, 0.0)
    narrow = 1.0 - 0.22 * front * smoothstep(-dz, -0.2, 0.6)  # the face below the cheekbones
    nose = 0.20 * a * np.exp(-((dz + 0.02) / 0.16) ** 2 - (dy / 0.09) ** 2) * front**6
    brow = 0.05 * a * np.exp(-((dz - 0.33) / 0.1) ** 2 - (dy / 0.45) ** 2) * front**3
    x = centre[0] + a * dx + nose + brow
    y = centre[1] + b * dy * narrow
    z = centre[2] + c * dz
    back = 1.0 - smoothstep(x, 0.2 * a, 0.55 * a)
    floor = 0.004 + 0.02 * (1.0 - smoothstep(x, -a, 0.0))
    z = np.where(z < floor, z + (floor - z) * back, z)
    return np.stack([x, y, z], axis=-1)


def _mouth(centre: np.ndarray, axes: np.ndarray) -> tuple[float, float]:
    """Height of the mouth line and front of the rami in the head frame [m]."""
    return float(centre[2] - 0.3 * axes[2]), float(0.2 * axes[0])


def _skull(centre: np.ndarray, axes: np.ndarray, jaw: bool, detail: int) -> Mesh:
    mouth, ramus = _mouth(centre, axes)

    def point(u: np.ndarray, v: np.ndarray) -> np.ndarray:
        p = _skull_point(centre, axes, u, v)
        if jaw:  # the mandible below the mouth replaces the lower face
            x, z = p[..., 0], p[..., 2]
            lift = smoothstep(x, ramus, ramus + 0.15 * axes[0])
            p[..., 2] = np.where(z < mouth, z + (mouth - z) * lift, z)
        return p

    return parametric(point, 8 * detail, 5 * detail)


def head_parts(model: ModelVisuals, detail: int = 8) -> list[Part]:
    """The head: skull with face, eyes, ears, occipital condyles; the mandible on a jaw model."""
    mass, inertia = model.inertia.get("head", (4.38, np.diag([18.1e-3, 21.5e-3, 14.2e-3])))
    axes = head_semi_axes(mass, inertia)
    centre = model.com_local.get("head", np.array([0.012, 0.0, 0.07]))
    a, b, c = axes
    jaw = "jaw" in model.rest
    parts = [Part("head", "skull", _skull(centre, axes, jaw, detail), SKIN, head=True)]
    for side, name in ((1.0, "left"), (-1.0, "right")):
        d = np.array([0.88, 0.34 * side, 0.18])
        d /= np.linalg.norm(d)
        eye = centre + axes * d - 0.004 * d
        parts.append(Part("head", f"eye_{name}", ellipsoid(eye, (0.011, 0.013, 0.009)), EYE))
        ear = centre + np.array([-0.06 * a, side * 0.99 * b, -0.05 * c])
        parts.append(Part("head", f"ear_{name}", ellipsoid(ear, (0.13 * a, 0.1 * b, 0.25 * c)),
                          SKIN, head=True))
        parts.append(Part("head", f"condyle_{name}", ellipsoid(
            (0.002, side * 0.014, 0.001), (0.011, 0.0055, 0.006), 16, 8), BONE, joint="c1_head"))
    if jaw:
        parts.append(_mandible(model, centre, axes, detail))
    return parts


def _mandible(model: ModelVisuals, centre: np.ndarray, axes: np.ndarray,
              detail: int) -> Part:
    """The lower face (mandible) in the jaw frame, hinged at the jaw joint.

    It is the head surface below the mouth line and in front of the rami, closed by flat faces
    there (hidden in the head while the mouth is shut).
    """
    hinge = model.rest["jaw"][:3, 3] - model.rest.get("head", np.eye(4))[:3, 3]
    mouth, ramus = _mouth(centre, axes)

    def point(u: np.ndarray, v: np.ndarray) -> np.ndarray:
        p = _skull_point(centre, axes, u, v) * [1.0, 0.97, 1.0]
        p[..., 2] = np.minimum(p[..., 2], mouth + 0.004)
        p[..., 0] = np.maximum(p[..., 0], ramus - 0.01)
        return p - hinge

    return Part("jaw", "mandible", parametric(point, 8 * detail, 5 * detail), SKIN, head=True)


def vertebra_parts(model: ModelVisuals, level: str, detail: int = 8) -> list[Part]:
    """Body, posterior arch, spinous and transverse processes of one vertebra; its disc below."""
    gap, lam = _spacing(model, level)
    width, depth, spine = (lam * x for x in VERTEBRA_MM[level])
    parts: list[Part] = []
    if level != "c1":
        h = 0.7 * gap
        parts.append(Part(level, "body", _body(0.006 * lam, width / 2, depth / 2, h, detail),
                          BONE))
    arch_z = 0.45 * gap if level != "c1" else 0.45 * gap
    canal = (0.008 * lam, 0.012 * lam) if level != "c1" else (0.011 * lam, 0.014 * lam)
    back = -0.002 * lam if level != "c1" else 0.012 * lam
    ang = np.linspace(-0.5 * np.pi, 1.5 * np.pi, 25) if level == "c1" else \
        np.linspace(-0.25 * np.pi, -1.75 * np.pi, 15)
    ring = np.column_stack([back - canal[0] + canal[0] * np.cos(ang),
                            canal[1] * np.sin(ang), np.full(len(ang), arch_z)])
    semi = np.full((len(ring), 2), [0.0025 * lam, 0.0035 * lam])
    parts.append(Part(level, "arch", tube(ring, semi, ns=8, closed=level == "c1"), BONE))
    tip_dir = np.array([-np.cos(np.radians(25.0)), 0.0, -np.sin(np.radians(25.0))])
    start = np.array([back - 2 * canal[0], 0.0, arch_z])
    spinous = np.vstack([start, start + spine * tip_dir])
    parts.append(Part(level, "spinous", tube(smooth_path(spinous, 4),
                                             np.array([[0.0025, 0.005]] * 4) * lam, ns=8), BONE))
    for side in (1.0, -1.0):
        root = np.array([back - 0.3 * canal[0], side * canal[1], arch_z])
        tip = root + lam * np.array([0.002, side * (0.012 if level != "c1" else 0.018), -0.002])
        parts.append(Part(level, "transverse", tube(np.vstack([root, tip]),
                                                    np.array([[0.003, 0.003]] * 2) * lam, ns=8),
                          BONE))
        if level == "c1":
            mass_c = (0.004 * lam, side * 0.015 * lam, 0.5 * gap)
            parts.append(Part(level, "lateral_mass", ellipsoid(mass_c, (0.008 * lam,
                              0.0055 * lam, 0.0055 * lam), 16, 8), BONE))
    if level == "c2":
        dens = np.array([[0.004 * lam, 0.0, 0.6 * gap], [0.004 * lam, 0.0, 1.6 * gap]])
        parts.append(Part(level, "dens", tube(dens, np.array([[0.004, 0.004]] * 2) * lam,
                                              ns=10), BONE))
    below = {"c7": "torso"}.get(level, _ORDER[_ORDER.index(level) - 1])
    dims = VERTEBRA_MM[level if level != "c1" else "c2"]
    disc_w, disc_d = 0.5 * lam * dims[0], 0.5 * lam * dims[1]
    parts.append(Part(level, "disc", _body(0.006 * lam, disc_w, disc_d, 0.22 * gap, detail,
                                           z0=-0.25 * gap), DISC, joint=f"{below}_{level}"))
    return parts


def _slice_radius(model: ModelVisuals, level: str) -> float:
    seed = next(s for s in SEGMENTS if s.name == level)
    mass, inertia = model.inertia.get(level, (seed.mass, np.diag(seed.inertia)))
    return float(np.sqrt(2.0 * inertia[2, 2] / mass))


def neck_rings(model: ModelVisuals) -> list[tuple[str, float, float, float]]:
    """The neck's soft tissue as rings: (link, radius [m], x and z in the link frame [m]).

    One ring at each vertebra's lower joint, of the radius of the thin disc of that body's mass
    and axial inertia, one at the head joint (C1's radius) and one 12 mm into the torso (C7's);
    the replay lofts a translucent tube through them every frame, so the neck bends with the
    vertebrae.
    """
    levels = [lv for lv in ("c7", "c6", "c5", "c4", "c3", "c2", "c1") if lv in model.rest]
    rings: list[tuple[str, float, float, float]] = []
    for k, level in enumerate(levels):
        radius = _slice_radius(model, level)
        x = float(model.com_local.get(level, np.zeros(3))[0])
        if k == 0:
            rings.append((level, radius, x, -0.012))
        rings.append((level, radius, x, 0.0))
        if level == "c1":
            rings.append((level, radius, x, _spacing(model, level)[0]))
    return rings


def _body(x0: float, half_w: float, half_d: float, height: float, detail: int,
          z0: float = 0.0) -> Mesh:
    """A vertebral body: a superelliptic cylinder with rounded rims, from z0 up."""

    def point(u: np.ndarray, v: np.ndarray) -> np.ndarray:
        cu, su = np.cos(u), np.sin(u)
        r = (np.abs(cu) ** 3 + np.abs(su) ** 3) ** (-1.0 / 3.0)
        cv = -np.cos(v)
        rim = (1.0 - np.abs(cv) ** 6) ** (1.0 / 6.0)
        return np.stack([x0 + half_d * r * cu * rim, half_w * r * su * rim,
                         z0 + 0.5 * height * (1.0 + cv)], axis=-1)

    return parametric(point, 3 * detail, 2 * detail)


def torso_parts(model: ModelVisuals, detail: int = 8) -> list[Part]:
    """Upper torso with shoulders and upper arms, its top at T1."""
    t1 = model.rest.get("c7", np.eye(4))[:3, 3] - model.rest.get("torso", np.eye(4))[:3, 3]
    mass, inertia = model.inertia.get("torso", (49.14, np.eye(3) * 1.243))
    side = float(np.sqrt(6.0 * np.mean(np.diag(inertia)) / mass))  # cube of that inertia
    half_w, half_d, top = 0.5 * side, 0.275 * side, float(t1[2])

    def point(u: np.ndarray, v: np.ndarray) -> np.ndarray:
        s = 1.0 - np.cos(v)  # 0 bottom, 2 top
        z = top - 0.75 * side + 0.5 * (0.75 * side - 0.005) * s
        up = smoothstep(s, 1.5, 2.0)
        w = half_w * (0.8 + 0.1 * smoothstep(s, 0.0, 1.4)) * (1.0 - 0.7 * up)
        d = half_d * (1.0 - 0.5 * up)
        x = t1[0] + half_d * (0.55 - 0.6 * up)
        cu, su = np.cos(u), np.sin(u)
        r = (np.abs(cu) ** 2.6 + np.abs(su) ** 2.6) ** (-1.0 / 2.6)
        cap = np.sqrt(np.clip(1.0 - (1.0 - np.clip(s, 0, 2)) ** 8, 0.0, 1.0))
        return np.stack([x + d * r * cu * cap, w * r * su * cap, z], axis=-1)

    parts = [Part("torso", "trunk", parametric(point, 6 * detail, 4 * detail), GARMENT)]
    for sign in (1.0, -1.0):
        shoulder = t1 + np.array([0.3 * half_d, sign * 0.84 * half_w, -0.1 * side])
        parts.append(Part("torso", "shoulder", ellipsoid(shoulder, (0.13 * side, 0.15 * side,
                                                                    0.1 * side)), GARMENT))
        arm = np.vstack([shoulder, shoulder + [0.01, sign * 0.015, -0.55 * side]])
        parts.append(Part("torso", "arm", tube(arm, np.full((2, 2), 0.09 * side), ns=16),
                          GARMENT))
    return parts


def helmet_part(link: str, centre: np.ndarray, radius: float, detail: int = 8) -> Part:
    """A helmet shell of outer ``radius`` [m] about ``centre``, open at the face and the nape."""
    inner = radius - 0.012

    def point(u: np.ndarray, v: np.ndarray) -> np.ndarray:
        # Rim polar angle from the crown: low at the back (120 deg), high at the brow (70 deg).
        rim = np.radians(95.0 - 25.0 * np.cos(u))
        outer = v < 0.5 * np.pi
        theta = np.where(outer, v / (0.5 * np.pi), (np.pi - v) / (0.5 * np.pi)) * rim
        r = np.where(outer, radius, inner)
        d = np.stack([np.sin(theta) * np.cos(u), np.sin(theta) * np.sin(u), np.cos(theta)],
                     axis=-1)
        return centre + r[..., None] * d

    return Part(link, "helmet", parametric(point, 6 * detail, 4 * detail), HELMET)


def anatomy(model: ModelVisuals, detail: int = 8) -> tuple[list[Part], set[str]]:
    """The anatomical parts of a model and the links they draw.

    Links the shapes do not know (not torso, c1 to c7, head, jaw) keep their URDF visuals;
    a URDF visual named ``helmet`` becomes a helmet shell.

    Args:
        model: The URDF visuals and inertias (:func:`pinneck.apps.viz.urdf_visuals.load_visuals`).
        detail: Tessellation (8: about 9000 triangles for the whole model).

    Returns:
        The parts, and the links they replace.
    """
    parts: list[Part] = []
    links = set(model.rest)
    if "torso" in links and "c7" in links:
        parts += torso_parts(model, detail)
    for level in ("c7", "c6", "c5", "c4", "c3", "c2", "c1"):
        if level in links:
            parts += vertebra_parts(model, level, detail)
    if "head" in links:
        parts += head_parts(model, detail)
    for visual in model.visuals:
        if visual.kind == "sphere" and "helmet" in (visual.name, visual.link):
            parts.append(helmet_part(visual.link, visual.origin[:3, 3], visual.size[0], detail))
    drawn = {p.link for p in parts}
    return parts, drawn
