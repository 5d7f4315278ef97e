"""Neck injury criteria at the occipital condyle: Nij (FMVSS 208), Nkm and NIC.

Loads are taken in the SAE J211/1 upper-neck load-cell convention: axial force ``Fz > 0`` is
tension, moment ``My > 0`` is flexion (chin towards chest), shear ``Fx > 0`` anterior. That is
the load the head exerts on the neck, the negative of pinneck's joint-load channels (which give
the load *on* the head): ``Fz = -c1_head.force.z``, ``My = -c1_head.moment.y``,
``Fx = -c1_head.force.x`` (a head resting on the neck reads ``c1_head.force.z = +m g``:
compression). FMVSS 208 computes Nij with the moment at the occipital condyle and corrects a
dummy load cell's moment for its offset (``My - e*Fx``); pinneck's joint loads are already at
the occipital condyle, so no offset correction is applied.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pinneck.analysis.signals import check_signal, check_time, cumulative_trapezoid
from pinneck.exceptions import InputError

#: FMVSS 208 limit on each of the four Nij modes [-] (49 CFR 571.208 S6.6(a)).
NIJ_THRESHOLD = 1.0
#: Nkm limit [-] (Schmitt et al. 2001).
NKM_THRESHOLD = 1.0
#: NIC limit proposed by Boström et al. (1996) [m²/s²].
NIC_THRESHOLD = 15.0


@dataclass(frozen=True)
class ModePeak:
    """Largest value of one loading mode and the time it occurs.

    Attributes:
        value: Peak value [-] (0 when the mode never occurs).
        time_s: Time of the peak [s].
    """

    value: float
    time_s: float


@dataclass(frozen=True, kw_only=True)
class MomentIntercepts:
    """What Nij's and Nkm's intercepts share: the flexion-extension moment and the source.

    Attributes:
        flexion_nm: Critical moment in flexion [N·m].
        extension_nm: Critical moment in extension [N·m] (magnitude).
        source: Citation.
    """

    flexion_nm: float
    extension_nm: float
    source: str

    def force_limits(self) -> tuple[float, float]:
        """The critical force for a positive and a negative force [N]."""
        raise NotImplementedError

    def limits(self) -> tuple[float, float, float, float]:
        """(force positive, force negative, flexion, extension) intercepts [N, N, N·m, N·m]."""
        return (*self.force_limits(), self.flexion_nm, self.extension_nm)


@dataclass(frozen=True, kw_only=True)
class NijIntercepts(MomentIntercepts):
    """Critical intercepts of Nij = Fz/Fzc + My/Myc (and those of :class:`MomentIntercepts`).

    Attributes:
        tension_n: Fzc in tension [N].
        compression_n: Fzc in compression [N] (magnitude).
    """

    tension_n: float
    compression_n: float

    def force_limits(self) -> tuple[float, float]:
        """Tension, compression [N]."""
        return self.tension_n, self.compression_n


_CFR = "49 CFR 571.208 (FMVSS 208)"


def _nij(tension_n: float, compression_n: float, flexion_nm: float, extension_nm: float,
         source: str) -> NijIntercepts:
    return NijIntercepts(tension_n=tension_n, compression_n=compression_n,
                         flexion_nm=flexion_nm, extension_nm=extension_nm, source=source)


#: Nij intercepts by occupant size. All but ``95th_male`` are the FMVSS 208 values; the
#: 95th-percentile male is not an FMVSS 208 occupant, its intercepts are those NHTSA scaled for
#: it (Eppinger et al. 2000, Supplement: Development of Improved Injury Criteria II).
NIJ_INTERCEPTS: dict[str, NijIntercepts] = {
    "50th_male": _nij(6806.0, 6160.0, 310.0, 135.0,
                      f"{_CFR} S6.6(a), Hybrid III 50th percentile male"),
    "5th_female": _nij(4287.0, 3880.0, 155.0, 67.0,
                       f"{_CFR} S15.3.6, Hybrid III 5th percentile female"),
    "95th_male": _nij(8216.0, 7440.0, 415.0, 179.0,
                      "Eppinger et al. (2000), NHTSA, Hybrid III 95th percentile male"),
    "6yo": _nij(2800.0, 2800.0, 93.0, 37.0, f"{_CFR} S23.5, Hybrid III 6-year-old"),
    "3yo": _nij(2120.0, 2120.0, 68.0, 27.0, f"{_CFR} S21.5, Hybrid III 3-year-old"),
    "12mo": _nij(1460.0, 1460.0, 43.0, 17.0, f"{_CFR} S19.4, CRABI 12-month-old"),
}


@dataclass(frozen=True, kw_only=True)
class NkmIntercepts(MomentIntercepts):
    """Critical intercepts of Nkm = Fx/Fint + My/Mint (and those of :class:`MomentIntercepts`).

    Attributes:
        shear_n: Fint for anterior and posterior shear [N].
    """

    shear_n: float

    def force_limits(self) -> tuple[float, float]:
        """Anterior, posterior shear [N] (the same)."""
        return self.shear_n, self.shear_n


#: Nkm intercepts of Schmitt et al. (2001): shear from the Hybrid III/Mertz shear data, the
#: moments are Mertz & Patrick's (1971) 65 ft·lbf flexion and 35 ft·lbf extension limits.
NKM_INTERCEPTS = NkmIntercepts(
    shear_n=845.0, flexion_nm=88.1, extension_nm=47.5, source=
    "Schmitt K-U, Muser MH, Walz FH, Niederer PF: Nkm - a proposal for a neck protection "
    "criterion for low-speed rear-end impacts (IRCOBI 2001; Traffic Inj Prev 3:117-126, 2002)",
)


@dataclass(frozen=True, eq=False)
class FourModeResult:
    """Result of a four-mode neck criterion (:func:`nij` or :func:`nkm`).

    Attributes:
        value: Largest value of any mode [-].
        mode: Name of the mode holding it.
        time_s: Time of that value [s].
        peaks: Peak of each mode, by mode name.
        histories: Time history of each mode [-] (zero where another mode applies).
        intercepts: The intercepts used.
    """

    value: float
    mode: str
    time_s: float
    peaks: dict[str, ModePeak]
    histories: dict[str, NDArray[np.float64]]
    intercepts: NijIntercepts | NkmIntercepts


@dataclass(frozen=True, eq=False)
class NICResult:
    """Result of :func:`nic`.

    Attributes:
        value: Largest NIC inside the window [m²/s²].
        time_s: Time of that value [s].
        window_start_s: Onset of the head's rearward motion relative to T1 [s].
        window_end_s: End of the evaluation window [s].
        onset_found: Whether the relative velocity ever reached the onset speed (if not, the
            window starts at the first sample).
        history: NIC(t) over the whole record [m²/s²].
        relative_velocity: T1 minus head velocity in X [m/s].
        relative_acceleration: T1 minus head acceleration in X [m/s²].
    """

    value: float
    time_s: float
    window_start_s: float
    window_end_s: float
    onset_found: bool
    history: NDArray[np.float64]
    relative_velocity: NDArray[np.float64]
    relative_acceleration: NDArray[np.float64]


def nij(
    time_s: ArrayLike,
    fz_n: ArrayLike,
    my_nm: ArrayLike,
    *,
    size: str = "50th_male",
    intercepts: NijIntercepts | None = None,
) -> FourModeResult:
    """Compute the FMVSS 208 neck injury criterion Nij and its four modes.

    ``Nij(t) = Fz/Fzc + My/Myc`` with the intercept for the sign of each load at that time; the
    four modes are NTE (tension-extension), NTF (tension-flexion), NCE (compression-extension)
    and NCF (compression-flexion); at each time exactly one applies and the others are zero.

    Args:
        time_s: Evenly spaced sample times [s].
        fz_n: Upper-neck axial force at the occipital condyle [N], tension positive
            (``-c1_head.force.z``).
        my_nm: Flexion-extension moment at the occipital condyle [N·m], flexion positive
            (``-c1_head.moment.y``). No load-cell offset correction is applied.
        size: Key of :data:`NIJ_INTERCEPTS`.
        intercepts: Explicit intercepts, overriding ``size``.

    Raises:
        InputError: On bad inputs or an unknown size.
    """
    if intercepts is None:
        if size not in NIJ_INTERCEPTS:
            raise InputError("size", None, size, f"one of {', '.join(NIJ_INTERCEPTS)}")
        intercepts = NIJ_INTERCEPTS[size]
    c = intercepts
    names = {(True, True): "NTF", (True, False): "NTE", (False, True): "NCF", (False, False): "NCE"}
    return _four_modes(time_s, fz_n, my_nm, ("fz_n", "my_nm"), names, c)


def nkm(
    time_s: ArrayLike, fx_n: ArrayLike, my_nm: ArrayLike, *,
    intercepts: NkmIntercepts = NKM_INTERCEPTS,
) -> FourModeResult:
    """Compute Nkm (Schmitt et al. 2001) and its four modes.

    ``Nkm(t) = Fx/Fint + My/Mint``; modes Nfa (flexion, anterior shear), Nfp (flexion,
    posterior shear), Nea (extension, anterior) and Nep (extension, posterior).

    Args:
        time_s: Evenly spaced sample times [s].
        fx_n: Upper-neck shear force at the occipital condyle [N], anterior positive
            (``-c1_head.force.x``). The value of Nkm does not depend on the sign of the shear
            (845 N both ways), only the name of the mode does.
        my_nm: Flexion-extension moment at the occipital condyle [N·m], flexion positive
            (``-c1_head.moment.y``).
        intercepts: Intercepts; default :data:`NKM_INTERCEPTS`.

    Raises:
        InputError: On bad inputs.
    """
    c = intercepts
    names = {(True, True): "Nfa", (False, True): "Nfp", (True, False): "Nea", (False, False): "Nep"}
    return _four_modes(time_s, fx_n, my_nm, ("fx_n", "my_nm"), names, c)


def nic(
    time_s: ArrayLike, t1_acc_x: ArrayLike, oc_acc_x: ArrayLike, *,
    t1_vel_x: ArrayLike | None = None, oc_vel_x: ArrayLike | None = None,
    window_s: float = 0.150, onset_speed: float = 0.01,
) -> NICResult:
    """Compute the Neck Injury Criterion of Boström et al. (1996).

    ``NIC(t) = 0.2 a_rel(t) + v_rel(t)**2`` with ``a_rel`` and ``v_rel`` the X (forward)
    acceleration and velocity of T1 minus those of the head at the occipital condyle. NICmax is
    the largest NIC in the first ``window_s`` of the head's rearward motion relative to T1:
    the window starts at the first sample at which ``v_rel >= onset_speed`` and ends
    ``window_s`` later. Without velocities, ``v_rel`` is the trapezoid integral of ``a_rel``
    from zero at the first sample.

    Args:
        time_s: Evenly spaced sample times [s].
        t1_acc_x: T1 acceleration in X [m/s²].
        oc_acc_x: Head acceleration at the occipital condyle in X [m/s²].
        t1_vel_x: T1 velocity in X [m/s] (give both velocities or neither).
        oc_vel_x: Head velocity at the occipital condyle in X [m/s].
        window_s: Length of the evaluation window [s].
        onset_speed: Relative speed that marks the onset of rearward head motion [m/s].

    Raises:
        InputError: On bad inputs.
    """
    t = check_time(time_s)
    a_rel = (check_signal(t1_acc_x, t.size, name="t1_acc_x")
             - check_signal(oc_acc_x, t.size, name="oc_acc_x"))
    if (t1_vel_x is None) != (oc_vel_x is None):
        raise InputError("t1_vel_x/oc_vel_x", None, "only one given", "both velocities or neither")
    v_rel = (cumulative_trapezoid(a_rel, t) if t1_vel_x is None or oc_vel_x is None
             else check_signal(t1_vel_x, t.size, name="t1_vel_x")
             - check_signal(oc_vel_x, t.size, name="oc_vel_x"))
    for name, value in (("window_s", window_s), ("onset_speed", onset_speed)):
        if not (isinstance(value, int | float) and np.isfinite(value) and value > 0):
            raise InputError(name, None, value, "a positive number")
    history = 0.2 * a_rel + v_rel**2
    moving = np.flatnonzero(v_rel >= onset_speed)
    start = float(t[moving[0]]) if moving.size else float(t[0])
    inside = np.flatnonzero((t >= start) & (t <= start + window_s * (1.0 + 1e-9)))
    k = int(inside[np.argmax(history[inside])])
    return NICResult(
        value=float(history[k]), time_s=float(t[k]), window_start_s=start,
        window_end_s=start + float(window_s), onset_found=bool(moving.size), history=history,
        relative_velocity=v_rel, relative_acceleration=a_rel,
    )


def _four_modes(
    time_s: ArrayLike,
    force: ArrayLike,
    moment: ArrayLike,
    names_in: tuple[str, str],
    names: dict[tuple[bool, bool], str],
    intercepts: NijIntercepts | NkmIntercepts,
) -> FourModeResult:
    """Evaluate ``|F|/F_c + |M|/M_c`` with sign-dependent intercepts, split into four modes.

    The intercepts' :meth:`~MomentIntercepts.limits` are (force positive, force negative,
    moment positive, moment negative); ``names`` maps (force >= 0, moment >= 0) to the mode.
    """
    limits = intercepts.limits()
    labels = ("force positive", "force negative", "moment positive", "moment negative")
    for label, limit in zip(labels, limits, strict=True):
        if not (np.isfinite(limit) and limit > 0):
            raise InputError("intercepts", label, limit, "a positive intercept")
    t = check_time(time_s)
    f = check_signal(force, t.size, name=names_in[0])
    m = check_signal(moment, t.size, name=names_in[1])
    f_pos, m_pos = f >= 0.0, m >= 0.0
    total = (np.abs(f) / np.where(f_pos, limits[0], limits[1])
             + np.abs(m) / np.where(m_pos, limits[2], limits[3]))
    histories: dict[str, NDArray[np.float64]] = {}
    peaks: dict[str, ModePeak] = {}
    for (fs, ms), name in names.items():
        mask = (f_pos == fs) & (m_pos == ms)
        history = np.where(mask, total, 0.0)
        k = int(np.argmax(history))
        histories[name] = history
        peaks[name] = ModePeak(float(history[k]), float(t[k]))
    best = max(peaks, key=lambda name: peaks[name].value)
    return FourModeResult(value=peaks[best].value, mode=best, time_s=peaks[best].time_s,
                          peaks=peaks, histories=histories, intercepts=intercepts)
