"""What a set of target flight modes asks of the quasi-static stability derivatives.

Used to read the paper's Table 1 ("our model" column) back into derivatives: which force and
moment derivatives of our model would have to change, and by how much, for its flight modes to
land on the printed eigenvalues.  It is a diagnosis, not a fit of the model: the answer says where
the paper's model differs from ours (say, a roll damping half of ours), not how to build it.

Quasi-static derivatives (residualisation of the rotor, the usual reduction to a 6-DOF derivative
model, Padfield ch. 4.3): with the state split into airframe f (9) and rotor r (32),
x_r' = A_rf x_f + A_rr x_r ~ 0 gives A_q = A_ff - A_fr A_rr^-1 A_rf, whose rows 0-5 hold
X_u ... N_r (per unit mass and inertia, SI).  They are reported; the modes are not taken from
A_q (it moves the hover roll-pitch pair by 10 %) but from the full 41-state A with the same
changes added to its rows 0-5, columns 0-5: a change there leaves A_fr A_rr^-1 A_rf alone, so it
is the same change of A_q.

Inverse problem: each of the 36 derivatives (rows X..N against columns u..r) moves by d_k s_k,
with s_k the size of its aerodynamic part (without the kinematic -omega x V term: Y_r holds -U0,
Z_q +U0) in the paper's nondimensional variables, floored at 0.05 sqrt(|a_ii a_jj|) there, so
that the scale does not depend on the units of the cross terms.  Minimised:
sum(mode residual^2) + mu^2 sum(d_k^2), the smallest relative changes that meet the targets
(mode residuals: mode_matching.mode_residuals).  Six eigenvalue conditions for 36 unknowns: the
answer is one of many, chosen by the smallest-change rule; only large, clear changes (the roll
damping, say) carry a message, and the kinematic choice above changes the small ones.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import least_squares

from .linear_model import LinearModel
from .mode_matching import flight_eigenvalues, match_modes, mode_residuals
from .states import STATE_NAMES, nondimensional_scale

#: the derivative rows (forces and moments) and columns (velocities and rates)
ROWS = "XYZLMN"
COLS = STATE_NAMES[:6]


def quasi_static(A: np.ndarray, n_airframe: int = 9) -> np.ndarray:
    """Airframe matrix with the rotor states residualised: A_ff - A_fr A_rr^-1 A_rf."""
    f, r = slice(0, n_airframe), slice(n_airframe, A.shape[0])
    return A[f, f] - A[f, r] @ np.linalg.solve(A[r, r], A[r, f])


def kinematic_part(velocity: np.ndarray) -> np.ndarray:
    """d(-omega x V)/d(omega) at omega = 0 in the force rows (6 x 6): d(u')/dq = -W0, ..."""
    u0, v0, w0 = velocity
    K = np.zeros((6, 6))
    K[0, 4], K[0, 5] = -w0, v0
    K[1, 3], K[1, 5] = w0, -u0
    K[2, 3], K[2, 4] = -v0, u0
    return K


@dataclass(frozen=True)
class Requirement:
    """One derivative's aerodynamic part (SI, per unit mass / inertia): ours and the value the
    targets ask for; change = d_k, the move in units of its scale (module docstring)."""

    name: str
    ours: float
    needed: float
    change: float

    @property
    def ratio(self) -> float:
        return self.needed / self.ours if self.ours != 0 else float("inf")

    def as_dict(self) -> dict:
        return {
            "name": self.name,
            "ours": self.ours,
            "needed": self.needed,
            "ratio": self.ratio,
            "change": self.change,
        }


@dataclass(frozen=True)
class RequirementResult:
    """The smallest-change derivative set and how well its modes meet the targets."""

    requirements: tuple[Requirement, ...]  # sorted by the size of the change
    modes_before: tuple[complex, ...]  # matched to the targets, in target order
    modes_after: tuple[complex, ...]
    residual_rms_before: float
    residual_rms_after: float

    def get(self, name: str) -> Requirement:
        for r in self.requirements:
            if r.name == name:
                return r
        raise KeyError(f"no derivative {name!r}: names are {ROWS[0]}_{COLS[0]} ... like 'L_p'")

    def as_dict(self) -> dict:
        def pairs(zs: tuple[complex, ...]) -> list[list[float]]:
            return [[z.real, z.imag] for z in zs]

        return {
            "requirements": [r.as_dict() for r in self.requirements],
            "modes_before": pairs(self.modes_before),
            "modes_after": pairs(self.modes_after),
            "residual_rms_before": self.residual_rms_before,
            "residual_rms_after": self.residual_rms_after,
        }


def required_derivatives(
    lm: LinearModel, targets: list, regularisation: float = 0.3, max_nfev: int = 400
) -> RequirementResult:
    """The smallest relative changes of the 36 derivatives that put lm's modes on `targets`."""
    tgt = [complex(a, b) for a, b in targets]
    idx = [(i, j) for i in range(6) for j in range(6)]
    rows, cols = np.array(idx).T
    aero = quasi_static(lm.A)[:6, :6] - kinematic_part(lm.x_trim[:3])
    s = nondimensional_scale(lm.omega, lm.radius)
    nd = s[:6, None] * np.abs(aero) / s[None, :6] / lm.omega  # |a| in the paper's variables
    floor = 0.05 * np.sqrt(np.abs(np.diag(nd))[:, None] * np.abs(np.diag(nd))[None, :])
    scale = np.maximum(nd, floor)[rows, cols] * lm.omega * s[cols] / s[rows]  # back to SI
    scale = np.where(scale > 0, scale, 1e-9)

    def moved(d: np.ndarray) -> np.ndarray:
        A = lm.A.copy()
        A[rows, cols] += d * scale
        return A

    def eigs(d: np.ndarray) -> np.ndarray:
        return flight_eigenvalues(moved(d), lm.omega, lm.radius)

    def residuals(d: np.ndarray) -> np.ndarray:
        return np.concatenate([mode_residuals(eigs(d), targets), regularisation * d])

    def outcome(d: np.ndarray) -> tuple[tuple[complex, ...], float]:
        """Modes matched to the targets (in target order) and the rms mode residual."""
        ev = eigs(d)
        by_target = {m.target: m.ours for m in match_modes(ev, targets)}
        modes = tuple(complex(by_target.get(t, np.nan)) for t in tgt)
        return modes, float(np.sqrt(np.mean(mode_residuals(ev, targets) ** 2)))

    d0 = np.zeros(len(idx))
    sol = least_squares(residuals, d0, diff_step=1e-3, max_nfev=max_nfev)
    reqs = tuple(
        Requirement(
            f"{ROWS[idx[k][0]]}_{COLS[idx[k][1]]}",
            float(aero[idx[k]]),
            float(aero[idx[k]] + sol.x[k] * scale[k]),
            float(sol.x[k]),
        )
        for k in np.argsort(-np.abs(sol.x))
    )
    (before, rms_before), (after, rms_after) = outcome(d0), outcome(sol.x)
    return RequirementResult(reqs, before, after, rms_before, rms_after)
