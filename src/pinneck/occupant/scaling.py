"""Scaled occupants: a URDF and a tissue set for another body size, by dimensional analysis.

The scaling law (``docs/scaling.md``) follows the impact-response scaling of Eppinger, Marcus
and Morgan (1984, SAE 840885) and Mertz (1984, SAE 840884), as used by Mertz et al. (1989, SAE
890756) to size the small-female and large-male dummies. Three reference ratios (subject /
reference) are chosen:

* λ_L, lengths: the stature ratio;
* λ_m, masses: the body-mass ratio;
* λ_E, tissue modulus: 1 by default (tissue of the same material properties).

Assumed: geometric similarity (every length by λ_L, every mass by λ_m) and the same tissue
constitutive shape. Everything else follows (density λ_ρ = λ_m/λ_L³):

* inertia λ_I = λ_m λ_L²;
* translational stiffness λ_k = λ_E λ_L (a modulus times area over length);
* time λ_T = sqrt(λ_m/λ_k) (the natural period of every mass-spring pair);
* force λ_F = λ_k λ_L, moment λ_F λ_L, acceleration λ_a = λ_L/λ_T², velocity λ_L/λ_T;
* stop-law constants (:mod:`pinneck.physics.tissue`): translational k0 by λ_k, k1 [N/m²] by λ_k/λ_L,
  c0 by λ_k λ_T, c1 by λ_k λ_T/λ_L, xmin and xmax by λ_L; rotational k0 and k1 by
  λ_kr = λ_k λ_L², c0 and c1 by λ_kr λ_T, xmin and xmax (angles) unchanged;
* postural muscles (:mod:`pinneck.physics.muscles`): kp and max_moment by λ_kr (a moment per angle,
  a moment), kd and joint_damping by λ_kr λ_T, shear_damping and axial_damping (translational
  dampings) by λ_k λ_T; their activation
  (:mod:`pinneck.physics.activation`): delay and time constant by λ_T, reference acceleration
  by λ_a.

Under these factors the equations of motion are invariant: the scaled model under the pulse
a'(t') = λ_a a(t'/λ_T) moves like the reference with lengths by λ_L and times by λ_T, angles
equal at corresponding times. Gravity (9.81 m/s² for every size) breaks that unless
λ_a = 1; the response to gravity is a small part of a crash response, but it is not similar.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from pinneck.exceptions import InputError, NotFoundError
from pinneck.io.tomlfile import read_toml
from pinneck.occupant.helmet import read_urdf, write_urdf
from pinneck.occupant.model import resolve_urdf
from pinneck.physics.tissue import TissueSet, load_tissue, scale_tissue

#: Hybrid III family sizes: (stature [m], mass [kg], source). 50M and 5F: NHTSA, "Hybrid III
#: 50th Percentile Male" and "Hybrid III 5th Percentile Female" pages (69.0 in, 172.3 lb; 59.1
#: in, 108.0 lb); 95M: 188 cm, 223 lb (Mertz et al. 1989, SAE 890756).
PRESETS: dict[str, tuple[float, float, str]] = {
    "5F": (1.501, 49.0, "Hybrid III 5th percentile female: 59.1 in, 108 lb (NHTSA)"),
    "50M": (1.753, 78.2, "Hybrid III 50th percentile male: 69.0 in, 172.3 lb (NHTSA)"),
    "95M": (1.88, 101.2, "Hybrid III 95th percentile male: 188 cm, 223 lb (Mertz et al. 1989)"),
}
#: The size the bundled (seed) model is taken to represent. The seed does not say; its head
#: (4.38 kg) is close to the Hybrid III 50th male's (4.54 kg), so we take the 50th male.
REFERENCE = "50M"


@dataclass(frozen=True)
class ScaleFactors:
    """Reference ratios λ_L, λ_m, λ_E and the factors derived from them (module docstring).

    Attributes:
        length: λ_L, length ratio.
        mass: λ_m, mass ratio.
        modulus: λ_E, tissue-modulus ratio.
    """

    length: float
    mass: float
    modulus: float = 1.0

    def __post_init__(self) -> None:
        for key in ("length", "mass", "modulus"):
            v = getattr(self, key)
            if isinstance(v, bool) or not isinstance(v, int | float) or not (
                    math.isfinite(v) and v > 0):
                raise InputError("scale", key, v, "a positive finite factor")

    @property
    def inertia(self) -> float:
        """λ_m λ_L²."""
        return self.mass * self.length**2

    @property
    def stiffness(self) -> float:
        """Translational stiffness λ_k = λ_E λ_L."""
        return self.modulus * self.length

    @property
    def time(self) -> float:
        """λ_T = sqrt(λ_m / λ_k)."""
        return math.sqrt(self.mass / self.stiffness)

    @property
    def acceleration(self) -> float:
        """λ_a = λ_L / λ_T²."""
        return self.length / self.time**2

    @property
    def force(self) -> float:
        """λ_F = λ_k λ_L."""
        return self.stiffness * self.length

    def tissue_factor(self, component: str, parameter: str) -> float:
        """Factor of one stop-law constant (``tissue_factor("ry", "c0")``)."""
        lam_l, lam_t = self.length, self.time
        if component.startswith("r"):
            k = self.stiffness * lam_l**2
            return {"k0": k, "k1": k, "c0": k * lam_t, "c1": k * lam_t,
                    "xmin": 1.0, "xmax": 1.0}[parameter]
        k = self.stiffness
        return {"k0": k, "k1": k / lam_l, "c0": k * lam_t, "c1": k * lam_t / lam_l,
                "xmin": lam_l, "xmax": lam_l}[parameter]

    def describe(self) -> dict[str, float]:
        """All factors by name (for provenance and printing)."""
        return {"length": self.length, "mass": self.mass, "modulus": self.modulus,
                "inertia": self.inertia, "stiffness": self.stiffness, "time": self.time,
                "acceleration": self.acceleration, "force": self.force}


def factors_for(*, preset: str | None = None, stature: float | None = None,
                mass: float | None = None, length_factor: float | None = None,
                mass_factor: float | None = None, modulus_factor: float = 1.0) -> ScaleFactors:
    """Scale factors from a preset, a stature [m] and mass [kg], or the factors themselves.

    Ratios are to :data:`REFERENCE` (the bundled model's size).
    """
    ref_stature, ref_mass, _ = PRESETS[REFERENCE]
    given = [preset is not None, stature is not None or mass is not None,
             length_factor is not None or mass_factor is not None]
    if sum(given) != 1:
        raise InputError("scale", "size", "preset / stature+mass / factors",
                         "exactly one of a preset, stature and mass, or the two factors")
    if preset is not None:
        if preset not in PRESETS:
            raise NotFoundError("size preset", preset, list(PRESETS))
        stature, mass = PRESETS[preset][:2]
    if stature is not None or mass is not None:
        if stature is None or mass is None:
            raise InputError("scale", "stature" if stature is None else "mass", None,
                             "both stature [m] and mass [kg]")
        return ScaleFactors(stature / ref_stature, mass / ref_mass, modulus_factor)
    if length_factor is None or mass_factor is None:
        raise InputError("scale", "length_factor" if length_factor is None else "mass_factor",
                         None, "both the length and the mass factor")
    return ScaleFactors(length_factor, mass_factor, modulus_factor)


def read_segment_factors(path: str | Path) -> dict[str, tuple[float, float]]:
    """Read per-link factors: a TOML file of ``[<link>] length = .. mass = ..`` tables.

    Returns:
        Link name -> (length factor, mass factor), both relative to the reference model.
    """
    p = Path(path)
    data = read_toml(p, source="scale", key="segment-factors")
    out = {}
    for link, table in data.items():
        if not isinstance(table, dict) or set(table) - {"length", "mass"}:
            raise InputError(p, link, table, "a table with keys length and mass")
        factors = ScaleFactors(float(table.get("length", 1.0)), float(table.get("mass", 1.0)))
        out[link] = (factors.length, factors.mass)
    return out


def _scale_origin(origin: np.ndarray | None, lam: float) -> np.ndarray | None:
    if origin is None:
        return None
    o = np.array(origin, dtype=float)
    o[:3, 3] *= lam
    return o


def scale_urdf(urdf_in: str | Path, urdf_out: str | Path, factors: ScaleFactors, *,
               segment_factors: dict[str, tuple[float, float]] | None = None) -> Path:
    """Write a geometrically scaled copy of a model (meshes through their URDF ``scale``).

    Every link's mass is multiplied by λ_m, its mass-centre offset by λ_L and its inertia by
    λ_m λ_L²; joint origins and prismatic limits by λ_L (the parent link's factor);
    visual origins, mesh scales and primitive sizes by λ_L. ``segment_factors`` overrides
    (λ_L, λ_m) per link name.

    Returns:
        The output path.
    """
    src = resolve_urdf(urdf_in)
    urdf = read_urdf(src)
    seg = dict(segment_factors or {})
    unknown = sorted(set(seg) - set(urdf.link_map))
    if unknown:
        raise NotFoundError("link (segment factors)", unknown[0], list(urdf.link_map))

    def of(link: str) -> tuple[float, float]:
        return seg.get(link, (factors.length, factors.mass))

    for link in urdf.robot.links:
        lam_l, lam_m = of(link.name)
        if link.inertial is not None:
            link.inertial.origin = _scale_origin(link.inertial.origin, lam_l)
            if link.inertial.mass is not None:
                link.inertial.mass = float(link.inertial.mass) * lam_m
            if link.inertial.inertia is not None:
                link.inertial.inertia = np.asarray(link.inertial.inertia) * lam_m * lam_l**2
        for part in [*link.visuals, *link.collisions]:
            part.origin = _scale_origin(part.origin, lam_l)
            geo = part.geometry
            if geo is None:
                continue
            if geo.mesh is not None:
                old = 1.0 if geo.mesh.scale is None else np.asarray(geo.mesh.scale, float)
                geo.mesh.scale = np.ones(3) * old * lam_l
            if geo.sphere is not None:
                geo.sphere.radius *= lam_l
            if geo.box is not None:
                geo.box.size = np.asarray(geo.box.size, float) * lam_l
            if geo.cylinder is not None:
                geo.cylinder.radius *= lam_l
                geo.cylinder.length *= lam_l
    for joint in urdf.robot.joints:
        lam_l = of(joint.parent)[0]
        joint.origin = _scale_origin(joint.origin, lam_l)
        if joint.type == "prismatic" and joint.limit is not None:
            for attr in ("lower", "upper"):
                if getattr(joint.limit, attr) is not None:
                    setattr(joint.limit, attr, getattr(joint.limit, attr) * lam_l)
    urdf.robot.name = f"{urdf.robot.name}_scaled"
    return write_urdf(urdf, urdf_out, src.parent)


def occupant_tissue(tissue: TissueSet, factors: ScaleFactors) -> TissueSet:
    """The tissue set with every stop-law constant scaled (:meth:`ScaleFactors.tissue_factor`).

    The muscles' kp and max_moment scale as a rotational stiffness, kd and joint_damping as a
    rotational damping, joint_damping_growth as the stops' c1, shear_damping and
    axial_damping as a translational damping; their activation's delay and time constant as
    a time, its reference acceleration as an acceleration (so that the scaled occupant's
    response is dynamically similar).
    """
    kr = factors.tissue_factor("ry", "k0")
    return scale_tissue(
        tissue, lambda joint, comp, name: factors.tissue_factor(comp, name),
        muscles={"kp": kr, "max_moment": kr, "kd": factors.tissue_factor("ry", "c0"),
                 "joint_damping": factors.tissue_factor("ry", "c0"),
                 "joint_damping_growth": factors.tissue_factor("ry", "c1"),
                 "shear_damping": factors.tissue_factor("x", "c0"),
                 "axial_damping": factors.tissue_factor("z", "c0")},
        activation={"delay": factors.time, "time_constant": factors.time,
                    "reference_acceleration": factors.acceleration},
        provenance={"scaled_from": tissue.source, "scaling_law": "pinneck.occupant.scaling "
                    "(docs/scaling.md)", "scale_factors": factors.describe()})


def write_scaled(out_dir: str | Path, factors: ScaleFactors, *, model: str | Path = "head_neck",
                 tissue: str | Path | TissueSet | None = None,
                 segment_factors: dict[str, tuple[float, float]] | None = None
                 ) -> tuple[Path, Path]:
    """Write ``<out_dir>/<model>_scaled.urdf`` (with meshes) and ``tissue_scaled.toml``.

    Returns:
        The URDF and tissue paths.
    """
    out = Path(out_dir)
    src = resolve_urdf(model)
    urdf = scale_urdf(src, out / f"{src.stem}_scaled.urdf", factors,
                      segment_factors=segment_factors)
    base = tissue if isinstance(tissue, TissueSet) else (
        load_tissue(tissue) if tissue is not None else load_tissue())
    path = out / "tissue_scaled.toml"
    path.write_text(occupant_tissue(base, factors).to_toml() + "\n")
    return urdf, path


__all__ = ["PRESETS", "REFERENCE", "ScaleFactors", "factors_for", "read_segment_factors",
           "occupant_tissue", "scale_urdf", "write_scaled"]
