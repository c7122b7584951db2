"""A stand-in 41-state model for unit tests of the MPC core (not the Puma physics model).

B is the paper's appendix hover B_p (spurious zero row dropped, heli_plant_node.paper_data).  A is
a hand-built nondimensional matrix with the fuselage/rotor structure of eq. 38: Euler-angle
kinematics, weakly damped body velocities with gravity coupling, rotor multiblade coordinates as
damped second-order blade equations, and rotor tilt (beta_c, beta_s) driving pitch and roll.
The heading psi is a pure integrator, as in the real model.  Its numbers are illustrative only.
"""

from __future__ import annotations

import numpy as np
from heli_plant_node.linear_model import LinearModel
from heli_plant_node.paper_data import appendix_b
from heli_plant_node.states import index

OMEGA, RADIUS = 27.0, 7.5


def standin_model(mass_scale: float = 1.0, condition: str = "hover_1kt") -> LinearModel:
    """The stand-in model; ``mass_scale`` < 1 speeds up fuselage dynamics (robustness tests)."""
    A = np.zeros((41, 41))
    i = index
    g_nd = 9.81 / (OMEGA**2 * RADIUS)
    k = 1.0 / mass_scale
    # kinematics (small angles): phi' = p, theta' = q, psi' = r (rates nondimensional)
    A[i("phi"), i("p")] = 1.0
    A[i("theta"), i("q")] = 1.0
    A[i("psi"), i("r")] = 1.0
    # body velocities: drag and gravity
    A[i("u"), i("u")] = -0.001 * k
    A[i("u"), i("theta")] = -g_nd
    A[i("v"), i("v")] = -0.002 * k
    A[i("v"), i("phi")] = g_nd
    A[i("w"), i("w")] = -0.01 * k
    # body rates: damping, rotor tilt moments, weak speed stability
    A[i("p"), i("p")] = -0.02 * k
    A[i("q"), i("q")] = -0.01 * k
    A[i("r"), i("r")] = -0.01 * k
    A[i("p"), i("beta_s")] = -0.06 * k
    A[i("q"), i("beta_c")] = -0.03 * k
    A[i("p"), i("v")] = -0.002 * k
    A[i("q"), i("u")] = 0.001 * k
    # rotor multiblade coordinates: q'' + c q' + w2 q = B u (+ body-rate coupling for flap)
    for dof, w2, c in (("beta", 1.05, 1.2), ("zeta", 0.3, 0.25),
                       ("beta2", 7.0, 1.6), ("beta3", 13.0, 2.0)):
        for comp in ("0", "c", "s", "d"):
            q, qd = i(f"{dof}_{comp}"), i(f"{dof}_{comp}_dot")
            A[q, qd] = 1.0
            A[qd, q] = -w2
            A[qd, qd] = -c
    A[i("beta_c_dot"), i("q")] = 1.0
    A[i("beta_s_dot"), i("p")] = 1.0
    A[i("r"), i("zeta_0_dot")] = 0.002 * k
    B = appendix_b(condition).copy()
    B[:6] *= k
    x_trim = np.zeros(41)
    x_trim[i("phi")], x_trim[i("theta")] = -0.0057, 0.0238
    u_trim = np.array([0.2686, 0.0094, -0.0255, 0.0952])
    return LinearModel.from_nondimensional(A, B, x_trim, u_trim, OMEGA, RADIUS,
                                           condition=f"standin:{condition}")
