"""State and input vectors of the 41-state model, in the order of the paper's eq. 38.

Fuselage: body velocities u, v, w (m/s), body rates p, q, r (rad/s), Euler angles phi, theta, psi
(rad). Rotor, in multiblade coordinates (eq. 9): root flap beta, lead-lag zeta, and the flap angles
of blade segments 2 and 3 (beta2, beta3, eq. 8), each with collective (0), cosine (c), sine (s) and
differential (d) components and their time derivatives (rad, rad/s).
"""

from __future__ import annotations

import numpy as np

_MBC = ("0", "c", "s", "d")
_ROTOR_DOF = ("beta", "zeta", "beta2", "beta3")

FUSELAGE_NAMES: tuple[str, ...] = ("u", "v", "w", "p", "q", "r", "phi", "theta", "psi")
ROTOR_NAMES: tuple[str, ...] = tuple(
    name for dof in _ROTOR_DOF for comp in _MBC for name in (f"{dof}_{comp}", f"{dof}_{comp}_dot")
)
STATE_NAMES: tuple[str, ...] = FUSELAGE_NAMES + ROTOR_NAMES
INPUT_NAMES: tuple[str, ...] = ("theta_0", "theta_c", "theta_s", "theta_T")
MEASURED: tuple[str, ...] = FUSELAGE_NAMES  # M_p = [I9, 0] (paper, MPC section)

N_STATES = len(STATE_NAMES)
N_INPUTS = len(INPUT_NAMES)
N_MEASURED = len(MEASURED)
assert N_STATES == 41 and N_INPUTS == 4

STATE_UNITS: tuple[str, ...] = ("m/s",) * 3 + ("rad/s",) * 3 + ("rad",) * 3 + ("rad", "rad/s") * 16
INPUT_UNITS: tuple[str, ...] = ("rad",) * 4

#: Slices into the state vector.
VEL = slice(0, 3)
RATES = slice(3, 6)
EULER = slice(6, 9)
ROTOR = slice(9, 41)


def index(name: str) -> int:
    """Index of a state by name (e.g. ``"theta"`` or ``"beta_c_dot"``)."""
    try:
        return STATE_NAMES.index(name)
    except ValueError:
        raise KeyError(f"unknown state {name!r}; states are {', '.join(STATE_NAMES)}") from None


def input_index(name: str) -> int:
    """Index of a control input by name."""
    try:
        return INPUT_NAMES.index(name)
    except ValueError:
        raise KeyError(f"unknown input {name!r}; inputs are {', '.join(INPUT_NAMES)}") from None


def nondimensional_scale(omega: float, radius: float) -> np.ndarray:
    """Diagonal S with x_nd = S x_SI (velocities / (Omega R), rates / Omega, angles unchanged).

    Time is psi = Omega t, so every time derivative in rad/s becomes per rad of azimuth
    (divide by Omega); the paper's hover A_p has -g/(Omega^2 R) = -1.79e-3 in the (u, theta)
    entry, which fixes the velocity scale Omega R (validation_targets.yaml).
    """
    s = np.ones(N_STATES)
    s[VEL] = 1.0 / (omega * radius)
    s[RATES] = 1.0 / omega
    s[ROTOR.start + 1 :: 2] = 1.0 / omega
    return s
