"""Main-rotor downwash: momentum theory (eq. 11) and the wake-skew cyclic component (eq. 10).

lambda_0 (m/s, positive down through the disc) solves T / (2 rho pi R^2) =
lambda_0 sqrt(u^2 + v^2 + (lambda_0 - w)^2) (eq. 11) with u, v, w the velocity in shaft axes (body
axes when the shaft is not tilted).  Wake angle chi = atan(u / (s_w w + lambda_0)) with s_w = +1 as
printed in eq. 10 (`paper`, model_data.md note 2) or -1 (`padfield`, the sign of eq. 11).
lambda_c = K lambda_0 tan(chi / 2), K = 15 pi / 23 as printed or 15 pi / 32 (Pitt-Peters);
lambda_s = 0.  The local downwash is lambda_0 + lambda_c (r / R) cos(psi) with r from the hub
centre and psi from the tail, i.e. more downwash over the rear of the disc in forward flight.

Wake angle outside the normal working state.  Pitt-Peters' lambda_c is derived for a wake leaving
the disc downwards, 0 <= chi <= pi/2.  When the denominator d = s_w w + lambda_0 is negative (the
wake blown up through the disc: a windmill-brake state, or a fast climb with the printed sign
s_w = +1) eq. 10 with atan2 gives chi -> pi and tan(chi/2) -> infinity, i.e. an unbounded lambda_c
(the nonlinear study of example 1 reached d < 0 in a 8.6 m/s climb and the momentum equation had
no root).  We measure chi from whichever disc axis the wake leaves along: chi = atan2(u, |d|), so
|chi| <= pi/2 and |lambda_c| <= K |lambda_0|, identical to eq. 10 whenever d >= 0 (every trim).

The three equations are algebraic: the model eliminates them by an inner solve on lambda_0 at
every evaluation (model.py, :func:`solve_momentum`), so the state stays the 41 of eq. 38.

Existence and the branch chosen.  With the blade-element thrust T(lambda_0) (it decreases with
lambda_0, or at most grows slowly, since lambda_c is bounded) the residual
f = T / (2 rho A) - lambda_0 sqrt(u^2 + v^2 + (lambda_0 - w)^2) tends to +infinity as
lambda_0 -> -infinity and to -infinity as lambda_0 -> +infinity, so a root exists for any thrust
sign (negative thrust gives an upwash, lambda_0 < 0).  The solve starts from the previous value
(the plant warm-starts with the last lambda_0, trim and linearisation from the hover momentum
value), brackets the root nearest to it by expanding steps, then refines by secant steps kept
inside the bracket with Brent's bisection safeguard, so it always converges (to 1e-12 relative).
Eq. 11's right-hand side lambda_0 sqrt(u^2 + v^2 + (lambda_0 - w)^2) is increasing in lambda_0
unless u^2 + v^2 < w^2 / 8 (steep descent, w > 0), where it falls on part of
w/2 < lambda_0 < w: only there can eq. 11 have several roots (the vortex-ring state, where
momentum theory itself is invalid).  Warm-started, the solve then follows the branch continuous
with hover (normal working state, lambda_0 > w in axial descent) until it folds, then jumps to
the windmill-brake branch (tests/model/test_inflow.py).  Momentum theory is not a model of the
vortex-ring state (Padfield 2007, sec. 3.2.1; Johnson 1980): results there are qualitative only.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from .errors import ModelError
from .params import HelicopterParams

#: relative convergence tolerance on lambda_0 (as before: 1e-12 (1 + |lambda_0|))
TOL = 1e-12
MAX_ITER = 200


def wake_skew(params: HelicopterParams, vel_shaft: np.ndarray, lambda0: np.ndarray) -> tuple:
    """(chi, lambda_c) for lambda0 (K,), eq. 10 (module docstring: |chi| <= pi/2)."""
    u, w = vel_shaft[..., 0], vel_shaft[..., 2]
    chi = np.arctan2(u, np.abs(params.wake_skew_w_sign * w + lambda0))
    return chi, params.wake_skew_gain * lambda0 * np.tan(0.5 * chi)


def momentum_residual(params: HelicopterParams, vel_shaft: np.ndarray, lambda0, thrust):
    """T / (2 rho A) - lambda_0 sqrt(u^2 + v^2 + (lambda_0 - w)^2), eq. 11 (units m^2/s^2)."""
    u, v, w = vel_shaft
    return thrust / (2.0 * params.air_density * params.disc_area) - lambda0 * np.sqrt(
        u * u + v * v + (lambda0 - w) ** 2
    )


def solve_momentum(
    residual: Callable[[np.ndarray], np.ndarray], guess: np.ndarray
) -> tuple[np.ndarray, int]:
    """Roots of the residual f(lambda_0), positive below and negative above the root.

    Vectorised over cases.  Secant steps on the last two iterates, safeguarded as in Brent's
    method: while no sign change has been seen (one-sided), a step is limited to
    +-0.5 (|lambda_0| + 1), forced towards the side where the root must lie, and the limit
    doubles on every full-length step, so the root is bracketed after finitely many steps; once
    bracketed, a secant step is accepted only if it stays strictly inside the bracket and is
    shorter than half the step before last (or below the tolerance: converged), otherwise the
    bracket is bisected.  Steps thus halve
    at least every second iteration: it always terminates, in 3-5 iterations from a warm start.
    Returns (lambda_0, iterations); raises ModelError if the residual is not finite (a state
    outside the model's domain).
    """
    x = np.array(guess, dtype=float).reshape(-1)
    n = x.size
    f = _finite(residual(x), x)
    x_prev = x * (1.0 + 1e-3) + 1e-3  # secant partner (as the previous solver)
    f_prev = _finite(residual(x_prev), x_prev)
    lo = np.full(n, -np.inf)  # f(lo) > 0
    hi = np.full(n, np.inf)  # f(hi) < 0
    for xs, fs in ((x_prev, f_prev), (x, f)):
        _tighten(xs, fs, lo, hi)
    expand = 0.5 * (np.abs(x) + 1.0)
    d = np.full(n, np.inf)  # last step and the one before (Brent's safeguard)
    e = np.full(n, np.inf)
    active = f != 0.0
    it = 0
    for it in range(1, MAX_ITER + 1):  # noqa: B007 (it is reported)
        if not active.any():
            break
        both = np.isfinite(lo) & np.isfinite(hi)
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            sec = x - f * (x - x_prev) / (f - f_prev)
        tiny = active & (np.abs(sec - x) < TOL * (1.0 + np.abs(x)))
        if tiny.any():  # converged: take the last step without another evaluation
            x = np.where(tiny, sec, x)
            active &= ~tiny
            if not active.any():
                break
        # one-sided: limited secant towards the open side
        towards = np.where(np.isfinite(lo), 1.0, -1.0)  # only lo (f > 0) known: root above
        step = np.where(np.isfinite(sec), np.clip(sec - x, -expand, expand), np.nan)
        wrong = ~np.isfinite(step) | (np.sign(step) != towards)
        step = np.where(wrong, towards * expand, step)
        expand = np.where(np.abs(step) >= expand, 2.0 * expand, expand)
        # bracketed: the secant step if inside and short enough, else bisection
        accept = (sec > lo) & (sec < hi) & (np.abs(sec - x) < 0.5 * np.abs(e))
        two = np.where(accept, sec, 0.5 * (lo + hi))
        new = np.where(active, np.where(both, two, x + step), x)
        e = np.where(both & active, np.where(accept, d, new - x), e)
        d = np.where(active, new - x, d)
        f_new = _finite(residual(new), new)
        tol = TOL * (1.0 + np.abs(new))
        done = (np.abs(new - x) < tol) | (f_new == 0.0)
        x_prev = np.where(active, x, x_prev)
        f_prev = np.where(active, f, f_prev)
        x = new
        f = np.where(active, f_new, f)
        _tighten(np.where(active, x, np.nan), f, lo, hi)
        done |= np.isfinite(lo) & np.isfinite(hi) & (hi - lo < tol)
        active &= ~done
    else:
        raise ModelError(
            f"inflow: the momentum equation (eq. 11) did not converge in {MAX_ITER} iterations "
            f"(lambda_0 {x[active]})"
        )
    return x, it


def _tighten(x, f, lo, hi) -> None:
    """Move the bracket ends in place to the new points (NaN x: no change)."""
    pos = (f > 0.0) & (x > lo)
    neg = (f < 0.0) & (x < hi)
    lo[pos] = x[pos]
    hi[neg] = x[neg]


def _finite(f: np.ndarray, x: np.ndarray) -> np.ndarray:
    if not np.all(np.isfinite(f)):
        raise ModelError(
            "inflow: the momentum residual (eq. 11) is not finite at lambda_0 "
            f"{x[~np.isfinite(f)]} m/s: the state is outside the model's domain (non-finite "
            "velocities, rates or blade angles)"
        )
    return f


def momentum_lambda0(params: HelicopterParams, vel_shaft: np.ndarray, thrust: float) -> float:
    """lambda_0 for a given thrust (eq. 11 alone); used as the initial guess."""
    vel = np.asarray(vel_shaft, dtype=float)
    lam0 = np.sqrt(max(abs(thrust), 1.0) / (2.0 * params.air_density * params.disc_area))
    lam, _ = solve_momentum(
        lambda lam: momentum_residual(params, vel, lam, thrust), np.array([lam0])
    )
    return float(lam[0])
