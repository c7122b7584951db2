"""Tail rotor (paper eqs. 16-20) and, for the `padfield` configuration, tailplane and fin.

Tail rotor: no flapping, no cant, no induced inflow; thrust F = [0, K_T theta_T, 0] (eq. 16) along
+y (starboard), which opposes the torque of the anticlockwise (seen from above) main rotor, at
r_T = [-x_T, 0, -z_T] (eq. 18), moment r_T x F (eq. 17).  Hub and shaft drag
D = 1/2 rho |V_T| V_T S cd with V_T = -(V_A + omega x r_T) (eqs. 19-20).

Empennage (not in the paper; Padfield 2007 Puma data, model_data.md): flat plates with linear lift
in the local flow, no rotor wash or fuselage interference: tailplane normal force
Z = 1/2 rho S_tp a_tp |V_x| V_z at [-x_tp, 0, 0]; fin side force Y = 1/2 rho S_fn a_fn |V_x| V_y at
[-x_fn, 0, -h_fn] (V = local air velocity).
"""

from __future__ import annotations

import numpy as np

from .params import HelicopterParams
from .rigid_body import cross


def tail_rotor_position(params: HelicopterParams) -> np.ndarray:
    return np.array([-params.tail_arm, 0.0, -params.tail_height])


def tail_loads(
    params: HelicopterParams, vel: np.ndarray, omega: np.ndarray, theta_t: float
) -> tuple[np.ndarray, np.ndarray]:
    """Force and moment about the cg of tail rotor, its hub drag and the empennage."""
    rho = params.air_density
    r_t = tail_rotor_position(params)
    thrust = np.array([0.0, params.tail_thrust_gain * theta_t, 0.0])
    v_t = -(vel + cross(omega, r_t))
    drag = 0.5 * rho * np.linalg.norm(v_t) * v_t * params.tail_hub_drag_area
    force = thrust + drag
    moment = cross(r_t, force)
    if params.tailplane_area > 0:
        r_tp = np.array([-params.tailplane_arm, 0.0, 0.0])
        v = -(vel + cross(omega, r_tp))
        f = np.array(
            [
                0.0,
                0.0,
                0.5 * rho * params.tailplane_area * params.tailplane_lift_slope * abs(v[0]) * v[2],
            ]
        )
        force = force + f
        moment = moment + cross(r_tp, f)
    if params.fin_area > 0:
        r_fn = np.array([-params.fin_arm, 0.0, -params.fin_height])
        v = -(vel + cross(omega, r_fn))
        f = np.array(
            [0.0, 0.5 * rho * params.fin_area * params.fin_lift_slope * abs(v[0]) * v[1], 0.0]
        )
        force = force + f
        moment = moment + cross(r_fn, f)
    return force, moment
