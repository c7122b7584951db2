"""Main rotor: blade kinematics (eqs. 1, 2, 8), blade-element aerodynamics (eqs. 4-7), multiblade
coordinates (eq. 9).  Everything is vectorised over azimuths (K), blades (4) and span points (9).

Geometry.  Each blade has a flap and a lag hinge at offset e (eq. 2) followed by three rigid
segments of lengths L_1, L_2, L_3 (fractions of R - e) whose flap angles are beta, beta2, beta3
(eq. 8: beta2 = beta + delta_1, beta3 = beta2 + delta_2); the lag angle zeta rotates the whole
blade.  The unit vector of a segment with flap angle b, in the rotating basis (radial, tangential
= direction of rotation, up) is d(b, zeta) = [cos b cos zeta, -sin zeta, sin b cos zeta], which is
eq. 2's direction; a point at arc length r from the hinge on segment k is
    p = [e, 0, 0] + sum_{m<k} L_m d(b_m, zeta) + s d(b_k, zeta),   s = r - sum_{m<k} L_m,
and in body axes r_P = r_hub + E(psi_i) p with E = C_BS [e_r, e_t, e_u],
e_r = (-cos psi, sin psi, 0) (psi from the tail, anticlockwise seen from above),
e_t = d e_r / d psi, e_u = up the shaft.

Kinematics (eq. 1).  With constant Omega, d/dt of the rotating basis gives
    p' = (a' - Omega b) e_r + (b' + Omega a) e_t + c' e_u
    p'' = (a'' - 2 Omega b' - Omega^2 a) e_r + (b'' + 2 Omega a' - Omega^2 b) e_t + c'' e_u
for p = (a, b, c); the absolute acceleration is
    a_P = (V' + omega x V) + omega' x r + omega x (omega x r) + 2 omega x r_rel' + r_rel''.
It is linear in (V', omega', q''), which gives the coupled mass matrix of model.py.

Aerodynamics (eqs. 4-7).  U_T, U_P are the components of the air velocity relative to the strip
(minus its inertial velocity, plus the downwash) along minus the chordwise unit vector t = -dd/dzeta
and minus the normal n = d x t; alpha = theta - U_P / U_T; the strip force is
dL n - (dL U_P / U_T + dD) t (eq. 7) with dL, dD of eq. 5 written without division:
    dL = rho/2 a0 c (theta U_T^2 - U_P U_T),   dL U_P/U_T = rho/2 a0 c (theta U_T U_P - U_P^2),
    dD = rho/2 c (delta_0 U_T^2 + delta_2 (theta U_T - U_P)^2).
These integrands are polynomials in r on each segment, so 3-point Gauss-Legendre per segment is
exact (model_data.md); reverse flow is not treated separately.  Pitch eq. 6 with r from the hinge.
Generalised forces follow by virtual work: Q_j = sum_P (dr_P/dq_j) . F_P.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from .params import HelicopterParams
from .rigid_body import cross

N_BLADES = 4
N_DOF = 4  # per blade: beta, zeta, beta2, beta3 (the order of states.py)
_GAUSS_XI = np.array([-np.sqrt(0.6), 0.0, np.sqrt(0.6)])
_GAUSS_W = np.array([5.0, 8.0, 5.0]) / 9.0
#: blade coordinate index of the flap angle of segment m
SEGMENT_DOF = (0, 2, 3)


@dataclass(frozen=True)
class RotorGeometry:
    """Span points and constant matrices of one rotor (cached per parameter set)."""

    arm: np.ndarray  # (9, 3): coefficient of d_m in the position of point p
    seg: np.ndarray  # (9,): segment of point p
    arclen: np.ndarray  # (9,): arc length from the hinge
    dr: np.ndarray  # (9,): quadrature length weight
    dm: np.ndarray  # (9,): strip mass
    c_bs: np.ndarray  # (3, 3) shaft -> body
    r_hub: np.ndarray  # (3,)
    blade_offsets: np.ndarray  # (4,) psi_i - psi
    signs: np.ndarray  # (4,) (-1)^i, i = 1..4
    sqrt_dm_rows: np.ndarray  # (4 * 9 * 3,) sqrt(dm) per row of the stacked point Jacobians
    test_mask: np.ndarray  # (9, 4): 1 where point p's loads enter blade row j (see test_mask())


@lru_cache(maxsize=16)
def geometry(params: HelicopterParams) -> RotorGeometry:
    L = params.blade_length * np.array(
        [
            params.segment_fraction_1,
            params.segment_fraction_2,
            1.0 - params.segment_fraction_1 - params.segment_fraction_2,
        ]
    )
    start = np.concatenate([[0.0], np.cumsum(L)[:-1]])
    arm = np.zeros((9, 3))
    seg = np.zeros(9, dtype=int)
    arclen = np.zeros(9)
    dr = np.zeros(9)
    for k in range(3):
        for g in range(3):
            p = 3 * k + g
            s = 0.5 * L[k] * (1.0 + _GAUSS_XI[g])
            arm[p, :k] = L[:k]
            arm[p, k] = s
            seg[p] = k
            arclen[p] = start[k] + s
            dr[p] = 0.5 * L[k] * _GAUSS_W[g]
    g_s = params.shaft_tilt
    c_bs = np.array(
        [[np.cos(g_s), 0.0, -np.sin(g_s)], [0.0, 1.0, 0.0], [np.sin(g_s), 0.0, np.cos(g_s)]]
    )
    i = np.arange(1, N_BLADES + 1)
    return RotorGeometry(
        arm=arm,
        seg=seg,
        arclen=arclen,
        dr=dr,
        dm=params.blade_line_density * dr,
        c_bs=c_bs,
        r_hub=np.array([params.hub_x, 0.0, -params.hub_height]),
        blade_offsets=-0.5 * np.pi * (i - 1),
        signs=(-1.0) ** i,
        sqrt_dm_rows=np.repeat(np.tile(np.sqrt(params.blade_line_density * dr), N_BLADES), 3),
        test_mask=test_mask(seg, params.segment_outboard_loads == 1.0),
    )


def test_mask(seg: np.ndarray, outboard_loads: bool) -> np.ndarray:
    """Which span points' loads enter each blade row: (9 points, 4 dof) of 0/1.

    Exact (outboard_loads): the virtual displacement dr_P/dq_j is used as it is, so the row of
    segment m carries the moments about its inner joint of its own strips and of every strip
    outboard of it (the shear transmitted through the joint): Lagrange's equations of the chain.
    Paper (not outboard_loads): the row of segment m keeps its own strips only (a moment balance of
    the segment alone about its inner joint, with the joint springs).  This is what the paper's
    A_p rows imply: with three equal segments and no hinge offset it reproduces the printed 40 kt
    root-flap and bending rows (stiffness, damping, w and control columns) within a few per cent,
    which the exact equations cannot (tools/calibrate_model.py, stage 1).  The lag row is the whole
    blade in both.  The airframe rows then follow the same free-body view (model._assemble): the
    blade loads act on the hub at the hinge, plus the flap and lag hinge reactions and the
    pitch-bearing moment; this is what the paper's 40 kt q row shows (pitch moment per unit
    beta_c -0.005, ours -0.0036, where the whole-system balance with these blade rows gives
    +0.085).  With the exact equations the whole-system balance is used; the two forms then agree
    (tests/model/test_subsystems.py).
    """
    mask = np.ones((9, N_DOF))
    if not outboard_loads:
        for m, j in enumerate(SEGMENT_DOF):
            mask[:, j] = seg == m
    return mask


# ---------------------------------------------------------------- multiblade transform (eq. 9)
def mbc_matrices(psi: np.ndarray, geo: RotorGeometry) -> tuple[np.ndarray, ...]:
    """T, dT/dpsi, d2T/dpsi2 (K, 4 blades, 4 comps [0, c, s, d]) and the blade azimuths (K, 4)."""
    psi_i = np.asarray(psi, dtype=float)[:, None] + geo.blade_offsets[None, :]
    c, s = np.cos(psi_i), np.sin(psi_i)
    one = np.ones_like(c)
    zero = np.zeros_like(c)
    sg = np.broadcast_to(geo.signs, c.shape)
    T = np.stack([one, c, s, sg], -1)
    T1 = np.stack([zero, -s, c, zero], -1)
    T2 = np.stack([zero, -c, -s, zero], -1)
    return T, T1, T2, psi_i


def mbc_inverse(T: np.ndarray) -> np.ndarray:
    """Exact inverse of T for 4 blades: rows (1/4) 1, (1/2) cos, (1/2) sin, (1/4) (-1)^i."""
    return np.swapaxes(T, -1, -2) * np.array([0.25, 0.5, 0.5, 0.25])[:, None]


def to_blades(q_mb: np.ndarray, qd_mb: np.ndarray, omega: float, T, T1):
    """Individual blade coordinates and rates (K, 4 blades, 4 dof) from multiblade (4 dof, 4)
    (or per case: (K, 4 dof, 4))."""
    sig = "kbc,jc->kbj" if q_mb.ndim == 2 else "kbc,kjc->kbj"
    q = np.einsum(sig, T, q_mb)
    qd = np.einsum(sig, T, qd_mb) + omega * np.einsum(sig, T1, q_mb)
    return q, qd


# ---------------------------------------------------------------- blade kinematics
@dataclass
class BladeKinematics:
    """Arrays over (K azimuths, 4 blades, 9 points)."""

    E: np.ndarray  # (K,4,3,3) rotating basis in body axes (columns e_r, e_t, e_u)
    r: np.ndarray  # (K,4,9,3) position, body
    v: np.ndarray  # (K,4,9,3) inertial velocity, body
    a_rest: np.ndarray  # (K,4,9,3) acceleration at zero V', omega', q''
    J: np.ndarray  # (K,4,9,3,4) d p / d q (rotating basis)
    t_hat: np.ndarray  # (K,4,9,3) chordwise unit vector (rotating basis)
    n_hat: np.ndarray  # (K,4,9,3) normal unit vector (rotating basis)
    psi_i: np.ndarray  # (K,4)
    r_hub_station: np.ndarray  # (K,4,9) radial distance from the hub centre (for lambda)
    r_hinge: np.ndarray  # (K,4,3) flap/lag hinge position, body


def yaw_free_rate(params: HelicopterParams, geo: RotorGeometry, omega_b: np.ndarray) -> np.ndarray:
    """The body rate the blades turn with: all of it (rotor_yaw_rate = 1), or without its part
    along the shaft (0: the paper's rotor, whose A_p r column is at most 7.9e-3 in every printed
    row, where ours with the yaw rate reaches 0.25; an ordering scheme drops r next to Omega).
    omega_b (..., 3)."""
    w = np.asarray(omega_b, dtype=float)
    if params.rotor_yaw_rate == 1.0:
        return w
    e = geo.c_bs[:, 2]
    return w - (w @ e)[..., None] * e


def kinematics(
    params: HelicopterParams,
    geo: RotorGeometry,
    vel: np.ndarray,
    omega_b: np.ndarray,
    q: np.ndarray,
    qd: np.ndarray,
    psi_i: np.ndarray,
) -> BladeKinematics:
    """Positions, velocities, rest accelerations and Jacobians of all span points.

    vel, omega_b: (3,) or per case (K, 3).  With params.rotor_yaw_rate = 0 (the paper's rotor)
    the blades turn with the fuselage rate less its shaft-axis part (yaw_free_rate); the carried
    acceleration omega x V of the hub keeps the whole rate."""
    Om = params.omega
    b = q[..., SEGMENT_DOF]  # (K,4,3)
    bd = qd[..., SEGMENT_DOF][..., None]
    z = q[..., 1][..., None]  # (K,4,1)
    zd = qd[..., 1][..., None, None]
    cb, sb, cz, sz = np.cos(b), np.sin(b), np.cos(z), np.sin(z)
    cbcz, sbcz, cbsz, sbsz = cb * cz, sb * cz, cb * sz, sb * sz
    # direction d(b, zeta) and its partial derivatives: kinds d, d_b, d_z, d_bb, d_bz, d_zz
    D = np.empty(cb.shape + (6, 3))
    D[..., 0, 0], D[..., 0, 1], D[..., 0, 2] = cbcz, -sz, sbcz
    D[..., 1, 0], D[..., 1, 1], D[..., 1, 2] = -sbcz, 0.0, cbcz
    D[..., 2, 0], D[..., 2, 1], D[..., 2, 2] = -cbsz, -cz, -sbsz
    D[..., 3, 0], D[..., 3, 1], D[..., 3, 2] = -cbcz, 0.0, -sbcz
    D[..., 4, 0], D[..., 4, 1], D[..., 4, 2] = sbsz, 0.0, -cbsz
    D[..., 5, 0], D[..., 5, 1], D[..., 5, 2] = -cbcz, sz, -sbcz
    # per segment: [d, d', d'' (velocity part), d_z] -> one contraction with the arms
    C = np.empty(cb.shape + (4, 3))
    C[..., 0, :] = D[..., 0, :]
    C[..., 1, :] = D[..., 1, :] * bd + D[..., 2, :] * zd
    C[..., 2, :] = D[..., 3, :] * bd**2 + 2.0 * D[..., 4, :] * bd * zd + D[..., 5, :] * zd**2
    C[..., 3, :] = D[..., 2, :]
    arm = geo.arm
    L = np.einsum("pm,kbmnc->kbpnc", arm, C)  # (K,4,9,4,3)
    K = q.shape[0]
    J = np.zeros((K, N_BLADES, 9, 3, N_DOF))
    J[..., 1] = L[..., 3, :]
    for m, j in enumerate(SEGMENT_DOF):
        J[..., j] = arm[None, None, :, m, None] * D[:, :, None, m, 1, :]
    # rotating-basis coefficients of position, velocity, and the velocity part of acceleration
    P = np.empty((K, N_BLADES, 9, 3, 3))
    a_ = L[..., 0, 0] + params.hinge_offset
    b_ = L[..., 0, 1]
    ad, bdd = L[..., 1, 0], L[..., 1, 1]
    P[..., 0, 0], P[..., 0, 1], P[..., 0, 2] = a_, b_, L[..., 0, 2]
    P[..., 1, 0] = ad - Om * b_
    P[..., 1, 1] = bdd + Om * a_
    P[..., 1, 2] = L[..., 1, 2]
    P[..., 2, 0] = L[..., 2, 0] - 2.0 * Om * bdd - Om**2 * a_
    P[..., 2, 1] = L[..., 2, 1] + 2.0 * Om * ad - Om**2 * b_
    P[..., 2, 2] = L[..., 2, 2]
    c, s = np.cos(psi_i), np.sin(psi_i)
    Es = np.zeros(psi_i.shape + (3, 3))  # shaft axes; columns e_r, e_t, e_u
    Es[..., 0, 0], Es[..., 1, 0] = -c, s
    Es[..., 0, 1], Es[..., 1, 1] = s, c
    Es[..., 2, 2] = -1.0
    E = geo.c_bs @ Es  # (K,4,3,3)
    R = np.einsum("kbij,kbpnj->kbpni", E, P)
    r = geo.r_hub + R[..., 0, :]
    r_rel_d = R[..., 1, :]
    w_body = np.asarray(omega_b, dtype=float)
    w = yaw_free_rate(params, geo, w_body)
    vel = np.asarray(vel, dtype=float)
    if w.ndim == 2:  # per case
        w, w_body, vel = w[:, None, None, :], w_body[:, None, None, :], vel[:, None, None, :]
    wr = cross(w, r)
    v = vel + wr + r_rel_d
    a_rest = cross(w_body, vel) + cross(w, wr) + 2.0 * cross(w, r_rel_d) + R[..., 2, :]
    # section unit vectors of each point's segment (rotating basis): t = -d_z, n = d x t
    segs = geo.seg
    t_hat = -D[:, :, segs, 2, :]
    n_hat = cross(D[:, :, segs, 0, :], t_hat)
    p = P[..., 0, :]
    r_hinge = geo.r_hub + params.hinge_offset * E[..., 0]
    return BladeKinematics(E, r, v, a_rest, J, t_hat, n_hat, psi_i, p[..., 0], r_hinge)


@dataclass
class BladeAero:
    f_rot: np.ndarray  # (K,4,9,3) strip forces, rotating basis
    thrust: np.ndarray  # (K,) along the shaft, up
    #: (K,4,9,3) their profile-drag (delta_0) part, rotating basis; only when the lag rows leave
    #: it out (params.lag_profile_drag = 0), else None
    f_profile: np.ndarray | None = None


def pitch(params: HelicopterParams, geo: RotorGeometry, u: np.ndarray, psi_i: np.ndarray):
    """Blade pitch at every point (eq. 6), (K,4,9); u (4,) or per case (K, 4)."""
    u = np.asarray(u, dtype=float)
    u0, uc, us = (u[0], u[1], u[2]) if u.ndim == 1 else (u[:, 0:1], u[:, 1:2], u[:, 2:3])
    cyc = u0 + uc * np.cos(psi_i) + us * np.sin(psi_i)
    return cyc[..., None] + params.twist * geo.arclen / params.radius


class AeroContext:
    """Precomputed parts of the strip aerodynamics that do not depend on the downwash."""

    def __init__(self, params, geo, kin: BladeKinematics, u: np.ndarray) -> None:
        self.params = params
        self.geo = geo
        self.kin = kin
        w_rot = -np.einsum("kbji,kbpj->kbpi", kin.E, kin.v)  # air velocity, rotating basis
        self.ut0 = -np.einsum("kbpi,kbpi->kbp", w_rot, kin.t_hat)
        self.up0 = -np.einsum("kbpi,kbpi->kbp", w_rot, kin.n_hat)
        self.theta = pitch(params, geo, u, kin.psi_i)
        # eq. 10's lambda_c: (r/R) cos(psi) (Pitt-Peters), or (r/R) alone on every azimuth
        # (params.wake_skew_azimuthal = 0: "linearly distributed along the blade", the paper)
        az = np.cos(kin.psi_i)[..., None] if params.wake_skew_azimuthal == 1.0 else 1.0
        self.coscyc = az * kin.r_hub_station / params.radius

    def _strip(self, lambda0: np.ndarray, lambdac: np.ndarray, profile: bool = False):
        """Normal and chordwise force of each strip (and, with profile, the chordwise force's
        profile-drag part 1/2 rho c dr delta_0 U_T^2)."""
        prm, kin = self.params, self.kin
        lam = lambda0[:, None, None] + lambdac[:, None, None] * self.coscyc
        # downwash velocity -lam e_u -> air velocity component; t_hat, n_hat z-components
        ut = self.ut0 + lam * kin.t_hat[..., 2]
        up = self.up0 + lam * kin.n_hat[..., 2]
        th = self.theta
        q = 0.5 * prm.air_density * prm.chord * self.geo.dr
        lift = q * prm.lift_slope * (th * ut * ut - up * ut)
        lift_phi = q * prm.lift_slope * (th * ut * up - up * up)
        drag_0 = q * prm.profile_drag * ut * ut
        drag = drag_0 + q * prm.drag_rise * (th * ut - up) ** 2
        return (lift, lift_phi + drag, drag_0) if profile else (lift, lift_phi + drag)

    def thrust(self, lambda0: np.ndarray, lambdac: np.ndarray) -> np.ndarray:
        """Aerodynamic force along the shaft (up), (K,): the e_u component of :meth:`loads`."""
        normal, chordwise = self._strip(lambda0, lambdac)
        kin = self.kin
        return (normal * kin.n_hat[..., 2] - chordwise * kin.t_hat[..., 2]).sum(axis=(1, 2))

    def loads(self, lambda0: np.ndarray, lambdac: np.ndarray) -> BladeAero:
        """Strip forces for downwash lambda0 + lambdac (r/R) cos(psi) (K,) each (or without the
        cos(psi), params.wake_skew_azimuthal)."""
        kin = self.kin
        if self.params.lag_profile_drag == 1.0:
            normal, chordwise = self._strip(lambda0, lambdac)
            f_profile = None
        else:
            normal, chordwise, drag_0 = self._strip(lambda0, lambdac, profile=True)
            f_profile = -drag_0[..., None] * kin.t_hat
        f = normal[..., None] * kin.n_hat - chordwise[..., None] * kin.t_hat
        return BladeAero(f, f[..., 2].sum(axis=(1, 2)), f_profile)
