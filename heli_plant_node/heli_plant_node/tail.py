"""Tail rotor (paper eqs. 16-20), tailplane and fin.

Tail rotor: no flapping, no cant, no induced inflow; thrust F = [0, K_T theta_T, 0] (eq. 16) along
+y (starboard), which opposes the torque of the anticlockwise (seen from above) main rotor, at
r_T = [-x_T, 0, -z_T] (eq. 18), moment r_T x F (eq. 17).

Tail-rotor inflow (`padfield` only; eq. 16 ignores it, so `paper` has k_v = 0): the thrust falls
when air flows through the disc along its inflow direction (-y), F_y = K_T theta_T + k_v V_T,y
with V_T the local air velocity below.  Blade element with uniform momentum inflow gives
C_T = (a s / 2)(theta / 3 - (mu_z + lambda_i) / 2), lambda_i = sqrt(C_T / 2), hence
dC_T / dmu_z = -4 a s lambda_i / (16 lambda_i + a s) and k_v = -rho A_T (Omega R)_T dC_T/dmu_z
(Padfield 2007, sec. 4.3: the tail rotor's contribution to N_r and N_v).  Puma tail rotor
(model_data.md, grade C): R_T 1.56 m, (Omega R)_T 217 m/s, a s = 5.73 x 0.19 (solidity assumed)
and the hover C_T 0.0086 (3.8 kN): k_v = 273 N s/m.  Hub and shaft drag
D = 1/2 rho |V_T| V_T S cd with V_T = -(V_A + omega x r_T) (eqs. 19-20).

Empennage (Padfield 2007 Puma data, model_data.md; the paper's text lists none, but its 40 kt A_p
q row needs the tailplane: config/helicopter/puma_paper.yaml): flat plates with linear lift in the
local flow, no fuselage interference: tailplane normal force
Z = 1/2 rho S_tp a_tp |V_x| (V_z + V_x i_tp) at [-x_tp, 0, 0], with the incidence i_tp
(leading edge up: lift up in forward flight, V_x < 0; the sign turns with the flow in rearward
flight) and the local air velocity V = -(V_A + omega x r_tp) + [0, 0, k_tp lambda_0 sin^2 chi]:
the tailplane in the main rotor's uniform downwash, as the paper puts the fuselage in it (eqs.
14-15), once the wake has skewed back onto it (wake_immersion, with chi the wake angle of eq.
10 as inflow.wake_skew computes it; in hover the tailplane, 8.9 m aft, lies outside the 7.5 m
disc, and sin^2 chi keeps the download and its speed derivative zero there; in rearward flight
the wake skews forward, away from it).  k_tp = tailplane_downwash_factor:
0 no rotor wash (`padfield`), 1 the fuselage's uniform downwash (`paper`: with it the 40 kt B_p
lag cross terms, which follow the 40 kt trim, are met; tests/model/test_validation.py).  Fin side
force Y = 1/2 rho S_fn a_fn |V_x| V_y at [-x_fn, 0, -h_fn].
"""

from __future__ import annotations

import numpy as np

from .params import HelicopterParams
from .rigid_body import cross


def tail_rotor_position(params: HelicopterParams) -> np.ndarray:
    return np.array([-params.tail_arm, 0.0, -params.tail_height])


def tail_loads(
    params: HelicopterParams, vel: np.ndarray, omega: np.ndarray, theta_t, lambda0, chi
) -> tuple[np.ndarray, np.ndarray]:
    """Force and moment about the cg of tail rotor, its hub drag and the empennage.

    vel, omega: (3,) or per case (K, 3); theta_t, lambda0 (main rotor downwash, m/s, positive
    down) and chi (its wake angle, eq. 10, inflow.wake_skew) scalar or (K,)."""
    rho = params.air_density
    vel, omega = np.asarray(vel, dtype=float), np.asarray(omega, dtype=float)
    shape = np.broadcast_shapes(vel.shape, omega.shape)
    r_t = tail_rotor_position(params)
    force = np.zeros(shape)
    v_t = -(vel + cross(omega, r_t))
    force[..., 1] = (
        params.tail_thrust_gain * np.asarray(theta_t, dtype=float)
        + params.tail_thrust_velocity_gain * v_t[..., 1]
    )
    force += (0.5 * rho * params.tail_hub_drag_area) * np.linalg.norm(v_t, axis=-1)[..., None] * v_t
    moment = cross(r_t, force)
    if params.tailplane_area > 0:
        r_tp = np.array([-params.tailplane_arm, 0.0, 0.0])
        k = 0.5 * rho * params.tailplane_area * params.tailplane_lift_slope
        wash = params.tailplane_downwash_factor * wake_immersion(lambda0, chi)
        force, moment = _add_surface(
            force, moment, vel, omega, r_tp, k, axis=2, incidence=params.tailplane_incidence,
            wash=wash,
        )
    if params.fin_area > 0:
        r_fn = np.array([-params.fin_arm, 0.0, -params.fin_height])
        k = 0.5 * rho * params.fin_area * params.fin_lift_slope
        force, moment = _add_surface(force, moment, vel, omega, r_fn, k, axis=1)
    return force, moment


def wake_immersion(lambda0, chi) -> np.ndarray:
    """The downwash the tailplane meets, lambda_0 sin^2 chi for chi > 0 (wake skewed back, eq. 10's
    wake angle as inflow.wake_skew computes it) and 0 otherwise: none in hover, where the
    tailplane lies outside the disc, or in rearward flight, where the wake skews forward; C1 in
    chi at 0, so the hover derivatives have no kink."""
    c = np.asarray(chi, dtype=float)
    return np.asarray(lambda0, dtype=float) * np.where(c > 0.0, np.sin(c) ** 2, 0.0)


def _add_surface(
    force, moment, vel, omega, r, k, axis: int, incidence: float = 0.0, wash=0.0
) -> tuple[np.ndarray, np.ndarray]:
    """Flat plate at r with normal along body `axis`: k |V_x| (V_axis + V_x i) (docstring);
    wash: downwards air velocity added to the local flow (m/s, scalar or (K,))."""
    v = -(vel + cross(omega, r))
    v = v + np.multiply.outer(wash, np.array([0.0, 0.0, 1.0]))
    f = np.zeros(np.broadcast_shapes(vel.shape, omega.shape))
    vx = v[..., 0]  # < 0 with the air from ahead
    f[..., axis] = k * np.abs(vx) * (v[..., axis] + vx * incidence)
    return force + f, moment + cross(r, f)
