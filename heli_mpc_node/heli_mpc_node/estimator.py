"""Kalman filter of the 41 perturbation states from the 9 noisy fuselage measurements.

Model (paper, "Constrained MPC"): x' = A x + B u + w_p, z = M_p x + v with M_p = [I9, 0],
discretised by exact ZOH at the controller's tick.  For offset-free tracking under model error
the state is augmented with output-disturbance integrators (Muske & Badgwell 2002; Pannocchia &
Rawlings 2003):  d(k+1) = d(k) + w_d,  z = M_p x + C_d d + v.

Which measured outputs get an integrator: an integrator on an output whose state is itself an
integrator of the model (the heading psi: nothing in A depends on it) cannot be told apart from
that state, making the augmented model undetectable.  So, as MATLAB's MPC Toolbox does by
default, candidates are added one by one and kept only if the PBH test at z = 1,
rank [[I - A, 0], [M_p, C_d]] = n + n_d, still holds.  Candidates: "auto" = all nine measured
outputs (Euler angles first, then rates, then velocities), "euler" = the Euler angles only.
With n_d = 8 of 9 outputs (all but psi) a steady-state filter has zero innovation at rest, so
the estimated Euler angles equal the measured ones and the MPC tracks them without offset.

Timing: :meth:`correct` with z_k gives x(k|k) (used by the MPC at tick k); :meth:`predict` with
the applied u_k gives x(k+1|k).  kind="steady": fixed gain L = P C'(C P C' + R)^-1 from the
discrete algebraic Riccati equation (scipy.linalg.solve_discrete_are); "time_varying": the
covariance is propagated every tick from P(0|-1) = the same Q (Joseph-form update).
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla
from heli_plant_node.states import MEASURED, N_MEASURED, N_STATES

from .settings import ConfigError, EstimatorSettings

_ORDER_AUTO = ("phi", "theta", "psi", "p", "q", "r", "u", "v", "w")


def choose_disturbances(Ad: np.ndarray, mode: str, tol: float = 1e-9) -> tuple[str, ...]:
    """The measured outputs that get an output-disturbance integrator (see module docstring)."""
    if mode == "none":
        return ()
    candidates = _ORDER_AUTO if mode == "auto" else ("phi", "theta", "psi")
    n = Ad.shape[0]
    C = np.zeros((N_MEASURED, n))
    C[:, :N_MEASURED] = np.eye(N_MEASURED)
    chosen: list[str] = []
    for name in candidates:
        trial = chosen + [name]
        Cd = np.zeros((N_MEASURED, len(trial)))
        for j, nm in enumerate(trial):
            Cd[MEASURED.index(nm), j] = 1.0
        M = np.block([[np.eye(n) - Ad, np.zeros((n, len(trial)))], [C, Cd]])
        sv = np.linalg.svd(M, compute_uv=False)
        if sv[-1] > tol * sv[0]:
            chosen = trial
    return tuple(chosen)


class KalmanEstimator:
    """Augmented-state Kalman filter; state xe = [x - x_trim (41); d (n_d)]."""

    def __init__(self, Ad: np.ndarray, Bd: np.ndarray, settings: EstimatorSettings) -> None:
        n, m = Bd.shape
        if Ad.shape != (N_STATES, N_STATES) or n != N_STATES:
            raise ConfigError(f"estimator: model must have {N_STATES} states, got {Ad.shape}")
        self.settings = settings
        self.disturbances = choose_disturbances(Ad, settings.disturbance)
        nd = len(self.disturbances)
        Cd = np.zeros((N_MEASURED, nd))
        for j, nm in enumerate(self.disturbances):
            Cd[MEASURED.index(nm), j] = 1.0
        self.Cd = Cd
        ne = n + nd
        self.A = np.eye(ne)
        self.A[:n, :n] = Ad
        self.B = np.zeros((ne, m))
        self.B[:n] = Bd
        self.C = np.zeros((N_MEASURED, ne))
        self.C[:, :N_MEASURED] = np.eye(N_MEASURED)
        self.C[:, n:] = Cd
        q = np.concatenate([np.square(settings.process_std),
                            np.full(nd, settings.disturbance_std**2)])
        self.Qn = np.diag(q)
        self.Rn = np.diag(np.square(settings.measurement_std))
        self.n, self.nd = n, nd
        self._I = np.eye(ne)
        if settings.kind == "steady":
            try:
                P = sla.solve_discrete_are(self.A.T, self.C.T, self.Qn, self.Rn)
            except (np.linalg.LinAlgError, ValueError) as exc:
                raise ConfigError(
                    f"estimator: no steady-state Kalman gain ({exc}); the model is not "
                    "detectable from the 9 measurements with this disturbance model "
                    "(try disturbance='none' or kind='time_varying')"
                ) from None
            self.P0 = P
            S = self.C @ P @ self.C.T + self.Rn
            self.L = np.linalg.solve(S, self.C @ P).T
        else:
            self.P0 = self.Qn.copy()
            self.L = None
        self.reset()

    def reset(self, xe: np.ndarray | None = None) -> None:
        """Back to x = trim, d = 0 (or the given augmented state) with the initial covariance."""
        self.x = np.zeros(self.n + self.nd) if xe is None else np.array(xe, dtype=float)
        self.P = self.P0.copy()

    def correct(self, dz: np.ndarray) -> np.ndarray:
        """Measurement update with dz = z - z_trim (9,); returns x(k|k)."""
        e = dz - self.C @ self.x
        if self.L is not None:
            self.x = self.x + self.L @ e
        else:
            P = self.P
            PCt = P @ self.C.T
            S = self.C @ PCt + self.Rn
            K = np.linalg.solve(S, PCt.T).T
            self.x = self.x + K @ e
            IKC = self._I - K @ self.C  # Joseph form: stays symmetric positive definite
            self.P = IKC @ P @ IKC.T + K @ self.Rn @ K.T
        return self.x

    def predict(self, du: np.ndarray) -> np.ndarray:
        """Time update with the applied input perturbation du (4,); returns x(k+1|k)."""
        self.x = self.A @ self.x + self.B @ du
        if self.L is None:
            P = self.A @ self.P @ self.A.T + self.Qn
            self.P = 0.5 * (P + P.T)
        return self.x

    def output_disturbance_map(self, measured_index: list[int]) -> np.ndarray:
        """Rows of C_d for the given measured outputs: the offset D of predicted outputs."""
        return self.Cd[measured_index]
