"""Where "physically absurd" starts: the bounds every input is checked against.

One place for the numbers; ``docs/inputs.md`` gives the same table with the reasons. Each
bound is far outside what a human head and neck (or the equipment and crash pulses they meet)
can have, so a value beyond it is a typo, a wrong unit or a broken file, never a study. The
bounds come from the seed's own tables (Tables 11.1.1 to 11.1.4,
:mod:`pinneck.occupant.seed_tables`), the shipped tissue set (``data/tissue/nbdl_calibrated.toml``)
and standard anthropometry and crash-test practice, as each comment says. The run budgets
(``max_t_end`` ...) are defaults of :class:`pinneck.physics.simulate.IntegrationOptions`, raised per
run.
"""

from __future__ import annotations

import math

from pinneck.occupant.seed_tables import STANDARD_GRAVITY

# --------------------------------------------------------------------------- bodies (URDF)
#: Largest mass of one body [kg]. The seed's torso (B1, Table 11.1.1) is 49.1 kg; the trunk
#: is about half the body mass (Winter, Biomechanics and Motor Control of Human Movement,
#: Table 4.1: trunk 0.497), and 300 kg bounds the heaviest people recorded.
MAX_BODY_MASS_KG = 150.0
#: Smallest mass of one body with mass [kg]: the seed's lightest bodies are the vertebrae
#: (0.25 kg) and the jaw (0.219 kg, section 11.2.2); 1 g is below any bone or helmet part.
MIN_BODY_MASS_KG = 1e-3
#: Largest radius of gyration [m]: a body's principal moments are at most m·r² with r this.
#: No body segment's mass lies further than 1 m from its mass centre (a 2.5 m stature).
MAX_GYRATION_RADIUS_M = 1.0
#: Smallest radius of gyration [m]: principal moments at least m·r². The seed's smallest is
#: C5's 0.028 m (0.20e-3 kg·m² for 0.25 kg); 1 mm would be a body smaller than a rice grain.
MIN_GYRATION_RADIUS_M = 1e-3
#: Largest distance [m] of a joint origin from its parent's reference point, and of a mass
#: centre from its body's reference point. The seed's largest is the torso-C7 offset, 0.20 m
#: (Table 11.1.3); a seated human's hip-to-vertex height is under 1 m.
MAX_OFFSET_M = 1.0

# --------------------------------------------------------------------------- helmet
#: Largest helmet mass [kg]: the seed's helmets are 0.8 to 2.15 kg (sections 11.1.2, 11.3);
#: a motorcycle helmet is 1.2-1.8 kg, a pilot's helmet with night-vision goggles about 3 kg;
#: 10 kg on a 4.4 kg head is no helmet.
MAX_HELMET_MASS_KG = 10.0
#: Largest helmet radius and mass-centre offset from the head's reference point [m]: the head
#: is drawn as a 0.085 m sphere, a full-face helmet's outer half-width is about 0.15 m.
MAX_HELMET_SIZE_M = 0.3

# --------------------------------------------------------------------------- excitation
#: Largest torso acceleration [m/s²] (200 g). The seed's pulses peak at 65-100 m/s², NBDL's
#: sleds at 15 g; a frontal crash pulse at the occupant rarely exceeds 60 g, and the raw NBDL
#: T1 channels' transients reach 108 g (data/nbdl/README.md). 200 g at the torso is not
#: survivable and far outside what the tissue law was fitted to.
MAX_TORSO_ACC_M_S2 = 200.0 * STANDARD_GRAVITY
#: Largest distance of a pulse onset from the run's start at t = 0 [s] (no run is longer than
#: a few seconds; far onsets lose the pulse to rounding: ``start = -1e300``).
MAX_PULSE_START_S = 1e3
#: Largest velocity change of a delta-V pulse [m/s]: 100 m/s = 360 km/h.
MAX_DELTA_V_M_S = 100.0
#: Largest torso rotation [rad] in a rotation table: half a turn.
MAX_TORSO_ANGLE_RAD = math.pi

# --------------------------------------------------------------------------- tables (time)
#: Smallest time step of a table [s]: 1 µs is a 1 MHz sample rate, beyond any crash-test
#: data acquisition (SAE J211/1 channels are sampled at 10-20 kHz; NBDL at 2 kHz).
MIN_TABLE_STEP_S = 1e-6
#: Largest median time step of a table [s]: 50 ms would draw a 100 ms crash pulse with two
#: samples; the seed's digitised pulses step 2 ms.
MAX_TABLE_STEP_S = 0.05
#: Shortest span of a table [s]: a 1 ms record holds no crash pulse.
MIN_TABLE_SPAN_S = 1e-3
#: Latest first time of an NBDL record relative to the run's start [s]: the run starts at t = 0
#: on the file's own time base (the bundled files start at 0 ms).
NBDL_START_TOLERANCE_S = 1e-9

#: Largest magnitude of a measured channel in a volunteer (NBDL) file, per file unit: head
#: and T1 accelerations 200 g (see MAX_TORSO_ACC_M_S2), displacements 1000 mm, angles 360 deg,
#: angular accelerations 1e5 rad/s² (volunteers reach 2000, injury tolerances are of order
#: 1e4).
MAX_MEASURED: dict[str, float] = {"g": 200.0, "mm": 1000.0, "deg": 360.0, "rad/s^2": 1e5}

# --------------------------------------------------------------------------- tissue
#: Largest stop-law constants, per component kind (translations / rotations), in the units of
#: pinneck.physics.tissue.units_of. Each is 100x (or more) beyond the stiffest and most damped
#: values shipped or measured: the shipped set's translational k0 is 6e4 N/m (Moroney et al. 1988
#: shear, ~60 N/mm; axial compression ~1.3e6 N/m) and k1 up to 2e8 N/m², its rotational k0
#: 0.05-0.9 N·m/rad, k1 up to 7e3 N·m/rad², c0 5.5 N·m·s/rad, c1 844 N·m·s/rad².
MAX_TISSUE: dict[str, dict[str, float]] = {
    "translation": {"k0": 1e8, "k1": 1e12, "c0": 1e5, "c1": 1e9},
    "rotation": {"k0": 1e4, "k1": 1e6, "c0": 1e3, "c1": 1e6},
}
#: The stops xmin, xmax are not bounded: a wide stop is a limp joint, which the divergence
#: check (translation_limit, rotation_limit) stops with the time and the joint.

#: Largest constants of the lumped postural muscles (pinneck.physics.muscles), in N·m/rad, N·m·s/rad
#: and N·m: the shipped fit is kp 150, kd 13, max_moment 28 N·m; the neck's maximal voluntary
#: extension moment is of order 30-60 N·m (Vasavada et al. 2001, Spine 26:1904), so 500 N·m
#: is no neck, and gains 100x the fit's are no reflex; joint_damping (the c0 they add to each
#: joint, pinneck.physics.muscle_damping) of 1e3 N·m·s/rad would be 200x the fitted joint c0;
#: shear_damping, axial_damping (N·s/m, added to the joints' translations) 1e5, 50x the fit's;
#: joint_damping_growth (N·m·s/rad², added to each ry stop's c1) 1e5, 100x the NBDL fit's c1.
MAX_MUSCLE: dict[str, float] = {"kp": 1e4, "kd": 1e3, "max_moment": 500.0,
                                "joint_damping": 1e3, "shear_damping": 1e5, "axial_damping": 1e5,
                                "joint_damping_growth": 1e5}

# --------------------------------------------------------------------------- integration
#: Largest relative tolerance: beyond a 10 % error per step the step control controls nothing
#: (``rtol = 1e300`` was accepted and gave 1.2e6 rad/s²).
MAX_RTOL = 0.1
#: Largest absolute tolerance [m, rad, m/s, rad/s]: 1 mm / 1 mrad, the width of the
#: translational stops (±1 mm in the shipped set).
MAX_ATOL = 1e-3
