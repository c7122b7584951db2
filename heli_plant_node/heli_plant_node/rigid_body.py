"""Rigid-body helpers: Euler-angle kinematics, gravity, skew matrices (Padfield 2007, ch. 3).

Body axes x forward, y starboard, z down; Euler angles (phi, theta, psi) in the 3-2-1 sequence.
"""

from __future__ import annotations

import numpy as np


def cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a x b over the last axis with broadcasting (faster than numpy.cross for small arrays)."""
    a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
    b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
    c0 = a1 * b2 - a2 * b1
    out = np.empty(c0.shape + (3,))
    out[..., 0] = c0
    out[..., 1] = a2 * b0 - a0 * b2
    out[..., 2] = a0 * b1 - a1 * b0
    return out


def skew(r: np.ndarray) -> np.ndarray:
    """[r x] such that skew(r) @ a = r x a; r (..., 3) -> (..., 3, 3)."""
    r = np.asarray(r, dtype=float)
    z = np.zeros(r.shape[:-1])
    return np.stack(
        [
            np.stack([z, -r[..., 2], r[..., 1]], -1),
            np.stack([r[..., 2], z, -r[..., 0]], -1),
            np.stack([-r[..., 1], r[..., 0], z], -1),
        ],
        -2,
    )


def euler_rates(phi: float, theta: float, p: float, q: float, r: float) -> np.ndarray:
    """(phi', theta', psi') from body rates (Padfield eq. 3.44)."""
    sp, cp = np.sin(phi), np.cos(phi)
    ct, tt = np.cos(theta), np.tan(theta)
    return np.stack([p + (q * sp + r * cp) * tt, q * cp - r * sp, (q * sp + r * cp) / ct], -1)


def gravity_body(phi: float, theta: float, g: float) -> np.ndarray:
    """Gravity acceleration in body axes."""
    return g * np.stack(
        [-np.sin(theta), np.sin(phi) * np.cos(theta), np.cos(phi) * np.cos(theta)], -1
    )


def body_to_earth(phi: float, theta: float, psi: float) -> np.ndarray:
    """C_EB: body-axes vector -> earth axes (north, east, down)."""
    sf, cf = np.sin(phi), np.cos(phi)
    st, ct = np.sin(theta), np.cos(theta)
    ss, cs = np.sin(psi), np.cos(psi)
    return np.array(
        [
            [ct * cs, sf * st * cs - cf * ss, cf * st * cs + sf * ss],
            [ct * ss, sf * st * ss + cf * cs, cf * st * ss - sf * cs],
            [-st, sf * ct, cf * ct],
        ]
    )
