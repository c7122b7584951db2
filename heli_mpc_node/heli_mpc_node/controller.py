"""The controller object: estimator + condensed MPC + QP back-end, one ``step`` per tick.

Per tick k (brief, "Times"): measurement z_k (9 absolute fuselage states, SI) and reference r_k
([phi, theta, psi] variations from trim, rad) in; absolute command u_k out, held over
[t_k, t_k+1).  Inside: x(k|k) from the Kalman filter, the QP of eqs. 27-29, u_k = u_{k-1} + du_0,
then the filter's time update with u_k.  A failed or infeasible QP never raises: the controller
holds u_{k-1} (clipped to the input limits) and reports ``held=True`` and the solver status.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from heli_plant_node.states import MEASURED, N_INPUTS, N_MEASURED

from .estimator import KalmanEstimator
from .mpc import OUTPUT_NAMES, CondensedMPC, check_model, discretize
from .qp import make_backend
from .settings import (
    ConfigError,
    EstimatorSettings,
    MPCSettings,
    field_names,
    updated,
)

_OUT_MEAS = [MEASURED.index(n) for n in OUTPUT_NAMES]


@dataclass(frozen=True)
class StepInfo:
    """What one controller step did.

    solve_time_s: QP update + solve wall time; step_time_s: the whole step (estimator + QP);
    iterations: solver iterations; status: solver status text (or why the step was held);
    held: the previous command was held; slack: the output-constraint slack eps (0 if hard);
    active: names of the constraints active anywhere in the horizon (e.g. "theta_s_max",
    "dtheta_c_min", "phi_max", "slack").
    """

    solve_time_s: float
    iterations: int
    status: str
    held: bool
    slack: float
    active: list[str] = field(default_factory=list)
    step_time_s: float = 0.0


class Controller:
    """Offset-free constrained MPC of the 41-state helicopter model (see module docstring).

    model: a heli_plant_node LinearModel (the controller's internal model, never changed by a
    plant change); euler_rate_trim: trim rates of [phi, theta, psi] (rad/s), nonzero for the
    heading in a steady turn, so the trim heading is psi_trim + rate * t_k.
    """

    def __init__(self, model: Any, mpc: MPCSettings | None = None,
                 estimator: EstimatorSettings | None = None,
                 euler_rate_trim: np.ndarray | None = None) -> None:
        check_model(model)
        self.model = model
        self._mpc_settings = mpc or MPCSettings()
        self._est_settings = estimator or EstimatorSettings()
        if not isinstance(self._mpc_settings, MPCSettings):
            raise ConfigError("Controller.mpc: expected an MPCSettings")
        if not isinstance(self._est_settings, EstimatorSettings):
            raise ConfigError("Controller.estimator: expected an EstimatorSettings")
        self.Ad, self.Bd, self.dt = discretize(model)
        self.x_trim = np.asarray(model.x_trim, dtype=float).copy()
        self.u_trim = np.asarray(model.u_trim, dtype=float).copy()
        rate = np.zeros(3) if euler_rate_trim is None else np.asarray(euler_rate_trim, float)
        if rate.shape != (3,) or not np.all(np.isfinite(rate)):
            raise ConfigError(f"Controller.euler_rate_trim: expected 3 finite rates, got {rate}")
        self.euler_rate_trim = rate
        self._static_trim = not np.any(rate)
        self._z_trim = self.x_trim[:N_MEASURED].copy()
        self._pending: dict[str, Any] = {}
        self.estimator = KalmanEstimator(self.Ad, self.Bd, self._est_settings)
        self._build()
        self.reset()

    # -- set-up -------------------------------------------------------------------------
    def _build(self) -> None:
        D = self.estimator.output_disturbance_map(_OUT_MEAS)
        self.mpc = CondensedMPC(self.model, self._mpc_settings, D, (self.Ad, self.Bd))
        self.backend = make_backend(self._mpc_settings.backend, self.mpc.qp,
                                    self._mpc_settings.max_iter)
        s = self._mpc_settings
        self._u_min = np.asarray(s.input_min)
        self._u_max = np.asarray(s.input_max)
        self._du_max = np.asarray(s.increment_max)
        self._y_lo, self._y_hi = self.mpc.output_bounds()
        self._fuse()

    def _fuse(self) -> None:
        """With a steady-state filter, fold the measurement update into the MPC's affine map.

        x(k|k) = (I - L C) x(k|k-1) + L dz, and [f; Y_free] = c0 + G [x(k|k); u; r], so
        [x(k|k); f; Y_free] = c + F [x(k|k-1); dz; u; r]: one product per tick.
        """
        est = self.estimator
        if est.L is None:
            self._F = None
            return
        G, c0, ne = self.mpc.affine_map()
        K1 = np.eye(ne) - est.L @ est.C
        K2 = est.L
        nm = K2.shape[1]
        F = np.zeros((ne + G.shape[0], ne + nm + G.shape[1] - ne))
        F[:ne, :ne], F[:ne, ne:ne + nm] = K1, K2
        F[ne:, :ne] = G[:, :ne] @ K1
        F[ne:, ne:ne + nm] = G[:, :ne] @ K2
        F[ne:, ne + nm:] = G[:, ne:]
        self._F = F
        self._c = np.concatenate([np.zeros(ne), c0])
        self._w = np.zeros(F.shape[1])
        self._ne, self._nm = ne, nm

    def reset(self) -> None:
        """Back to the trim: estimate at trim, previous command u_trim, tick 0."""
        self.estimator.reset()
        self.u_prev = self.u_trim.copy()
        self.tick = 0

    @property
    def settings(self) -> MPCSettings:
        return self._mpc_settings

    @property
    def estimator_settings(self) -> EstimatorSettings:
        return self._est_settings

    def reconfigure(self, **changes: Any) -> None:
        """Validate changes to MPCSettings / EstimatorSettings fields; apply them next step.

        Raises ConfigError naming the field if a change is unknown or invalid.  The estimate and
        the previous command are kept (disturbance estimates too when their set is unchanged).
        """
        pending = {**self._pending, **changes}
        mpc_keys = set(field_names(MPCSettings))
        est_keys = set(field_names(EstimatorSettings))
        unknown = sorted(set(pending) - mpc_keys - est_keys)
        if unknown:
            raise ConfigError(
                f"reconfigure: unknown parameter(s) {unknown}; known: "
                f"{', '.join(sorted(mpc_keys | est_keys))}"
            )
        updated(self._mpc_settings, {k: v for k, v in pending.items() if k in mpc_keys})
        updated(self._est_settings, {k: v for k, v in pending.items() if k in est_keys})
        self._pending = pending

    def _apply_pending(self) -> None:
        mpc_keys = set(field_names(MPCSettings))
        mpc_ch = {k: v for k, v in self._pending.items() if k in mpc_keys}
        est_ch = {k: v for k, v in self._pending.items() if k not in mpc_keys}
        self._pending = {}
        if est_ch:
            old = self.estimator
            self._est_settings = updated(self._est_settings, est_ch)
            self.estimator = KalmanEstimator(self.Ad, self.Bd, self._est_settings)
            xe = np.zeros(self.estimator.n + self.estimator.nd)
            xe[: old.n] = old.x[: old.n]
            if old.disturbances == self.estimator.disturbances:
                xe[old.n:] = old.x[old.n:]
            self.estimator.reset(xe)
        if mpc_ch:
            self._mpc_settings = updated(self._mpc_settings, mpc_ch)
        self._build()

    # -- the loop -----------------------------------------------------------------------
    def trim_measurement(self, tick: int) -> np.ndarray:
        """The measurement at trim at tick k (the heading advances in a turn)."""
        z = self.x_trim[:N_MEASURED].copy()
        z[6:9] += self.euler_rate_trim * (tick * self.dt)
        return z

    def step(self, measurement: np.ndarray, reference: np.ndarray) -> tuple[np.ndarray, StepInfo]:
        """One tick: (absolute command (4,), StepInfo).  Never raises on solver trouble."""
        t0 = time.perf_counter()
        if self._pending:
            self._apply_pending()
        z = np.asarray(measurement, dtype=float)
        r = np.asarray(reference, dtype=float)
        if z.shape != (N_MEASURED,) or r.shape != (3,):
            raise ConfigError(
                f"Controller.step: measurement must have shape (9,), reference (3,); got "
                f"{z.shape} and {r.shape}"
            )
        du_prev = self.u_prev - self.u_trim
        if not math.isfinite(float(z.sum() + r.sum())):  # NaN or inf anywhere
            u = np.minimum(np.maximum(self.u_prev, self._u_min), self._u_max)
            self._finish(u)
            return u.copy(), StepInfo(0.0, 0, "invalid_input", True, 0.0, [],
                                      time.perf_counter() - t0)
        r = np.minimum(np.maximum(r, self._y_lo[:3]), self._y_hi[:3])
        z_trim = self._z_trim if self._static_trim else self.trim_measurement(self.tick)
        if self._F is not None:
            w, ne, nm = self._w, self._ne, self._nm
            w[:ne] = self.estimator.x
            w[ne:ne + nm] = z - z_trim
            w[ne + nm:ne + nm + N_INPUTS] = du_prev
            w[ne + nm + N_INPUTS:] = r
            v = self._c + self._F @ w
            self.estimator.x = v[:ne]
            f, lower, upper = self.mpc.assemble(v[ne:], du_prev)
        else:
            xe = self.estimator.correct(z - z_trim)
            f, lower, upper = self.mpc.vectors(xe, du_prev, r)
        res = self.backend.solve(f, lower, upper)
        if res.ok:
            dz = res.z
            # safety net against solver round-off only: both limits are QP constraints
            du0 = np.minimum(np.maximum(dz[:N_INPUTS], -self._du_max), self._du_max)
            u = np.minimum(np.maximum(self.u_prev + du0, self._u_min), self._u_max)
            slack = max(float(dz[-1]), 0.0) if self.mpc.soft else 0.0
            active = self.mpc.active_names(res.upper_active, res.lower_active, slack)
            held = False
        else:
            u = np.minimum(np.maximum(self.u_prev, self._u_min), self._u_max)
            slack, active, held = float("nan"), [], True
        self._finish(u)
        return u.copy(), StepInfo(res.solve_time_s, res.iterations, res.status, held, slack,
                                  active, time.perf_counter() - t0)

    def _finish(self, u: np.ndarray) -> None:
        self.estimator.predict(u - self.u_trim)
        self.u_prev = u
        self.tick += 1
