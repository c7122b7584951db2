"""Main-rotor downwash: momentum theory (eq. 11) and the wake-skew cyclic component (eq. 10).

lambda_0 (m/s, positive down through the disc) solves T / (2 rho pi R^2) =
lambda_0 sqrt(u^2 + v^2 + (lambda_0 - w)^2) (eq. 11) with u, v, w the velocity in shaft axes (body
axes when the shaft is not tilted).  Wake angle chi = atan(u / (s_w w + lambda_0)) with s_w = +1 as
printed in eq. 10 (`paper`, model_data.md note 2) or -1 (`padfield`, the sign of eq. 11).
lambda_c = K lambda_0 tan(chi / 2), K = 15 pi / 23 as printed or 15 pi / 32 (Pitt-Peters);
lambda_s = 0.  The local downwash is lambda_0 + lambda_c (r / R) cos(psi) with r from the hub
centre and psi from the tail, i.e. more downwash over the rear of the disc in forward flight.

The three equations are algebraic: the model eliminates them by an inner Newton solve on lambda_0
at every evaluation (model.py), so the state stays the 41 of eq. 38.
"""

from __future__ import annotations

import numpy as np

from .params import HelicopterParams


def wake_skew(params: HelicopterParams, vel_shaft: np.ndarray, lambda0: np.ndarray) -> tuple:
    """(chi, lambda_c) for lambda0 (K,), eq. 10; vel_shaft (3,) or per case (K, 3)."""
    u, w = vel_shaft[..., 0], vel_shaft[..., 2]
    chi = np.arctan2(u, params.wake_skew_w_sign * w + lambda0)
    return chi, params.wake_skew_gain * lambda0 * np.tan(0.5 * chi)


def momentum_residual(params: HelicopterParams, vel_shaft: np.ndarray, lambda0, thrust):
    """T / (2 rho A) - lambda_0 sqrt(u^2 + v^2 + (lambda_0 - w)^2), eq. 11 (units m^2/s^2)."""
    u, v, w = vel_shaft
    return thrust / (2.0 * params.air_density * params.disc_area) - lambda0 * np.sqrt(
        u * u + v * v + (lambda0 - w) ** 2
    )


def momentum_lambda0(params: HelicopterParams, vel_shaft: np.ndarray, thrust: float) -> float:
    """lambda_0 for a given thrust (eq. 11 alone), by Newton; used as the initial guess."""
    lam = np.sqrt(max(thrust, 1.0) / (2.0 * params.air_density * params.disc_area))
    for _ in range(50):
        f = momentum_residual(params, vel_shaft, lam, thrust)
        h = 1e-6 * max(1.0, lam)
        df = (momentum_residual(params, vel_shaft, lam + h, thrust) - f) / h
        step = f / df
        lam -= step
        if abs(step) < 1e-13 * max(1.0, abs(lam)):
            break
    return float(lam)
