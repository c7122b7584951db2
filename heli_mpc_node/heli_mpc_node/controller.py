"""The controller object: estimator + condensed MPC + QP back-end, one ``step`` per tick.

Per tick k (brief, "Times"): measurement z_k (9 absolute fuselage states, SI) and reference r_k
([phi, theta, psi] variations from trim, rad) in; absolute command u_k out, held over
[t_k, t_k+1).  Inside: x(k|k) from the Kalman filter, the QP of eqs. 27-29, u_k = u_{k-1} + du_0,
then the filter's time update with u_k.  A failed or infeasible QP never raises: the controller
holds u_{k-1} (clipped to the input limits) and reports ``held=True`` and the solver status; so
does a measurement or reference with NaN/inf (status "invalid_input", the measurement update is
skipped).  A reference outside the Euler-angle limits is clipped to them (the reference module
warns about that when the scenario is built).  With a steady-state filter both Kalman updates
and the MPC's vectors are one matrix-vector product per tick (see ``_fuse``).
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


@dataclass(slots=True)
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
        self.mpc = CondensedMPC(self.model, self._mpc_settings, D, (self.Ad, self.Bd),
                                self.estimator.state_disturbance_map())
        self.backend = make_backend(self._mpc_settings.backend, self.mpc.qp,
                                    self._mpc_settings.max_iter)
        s = self._mpc_settings
        self._u_min = np.asarray(s.input_min)
        self._u_max = np.asarray(s.input_max)
        self._du_max = np.asarray(s.increment_max)
        self._du_min = -self._du_max
        self._y_lo, self._y_hi = self.mpc.output_bounds()
        self._r_lo, self._r_hi = self._y_lo[:3].copy(), self._y_hi[:3].copy()
        self._fuse()

    def _fuse(self) -> None:
        """With a steady-state filter, fold both Kalman updates into the MPC's affine map.

        x(k|k-1) = A x(k-1|k-1) + B du(k-1),  x(k|k) = (I - L C) x(k|k-1) + L dz(k), and the
        MPC's v = c0 + G [x(k|k); du(k-1); r(k)] (mpc.affine_map), so with
        w = [x(k-1|k-1); du(k-1); dz(k); r(k)] one product gives [x(k|k); v] = c + F w.
        """
        est = self.estimator
        if est.L is None:
            self._F = None
            return
        G, c0, ne = self.mpc.affine_map()
        K = np.eye(ne) - est.L @ est.C  # (I - L C)
        KA, KB, L = K @ est.A, K @ est.B, est.L
        nm = L.shape[1]
        Gx, Gu, Gr = G[:, :ne], G[:, ne:ne + N_INPUTS], G[:, ne + N_INPUTS:]
        F = np.zeros((ne + G.shape[0], ne + N_INPUTS + nm + 3))
        cols = (slice(0, ne), slice(ne, ne + N_INPUTS), slice(ne + N_INPUTS, ne + N_INPUTS + nm),
                slice(ne + N_INPUTS + nm, F.shape[1]))
        F[:ne, cols[0]], F[:ne, cols[1]], F[:ne, cols[2]] = KA, KB, L
        F[ne:, cols[0]], F[ne:, cols[1]] = Gx @ KA, Gx @ KB + Gu
        F[ne:, cols[2]], F[ne:, cols[3]] = Gx @ L, Gr
        self._F = F
        c = np.concatenate([np.zeros(ne), c0])
        # w carries the absolute u(k-1) and z(k): fold -u_trim (and a constant z_trim) into c
        self._c = c - F[:, cols[1]] @ self.u_trim
        self._c_static = self._c - F[:, cols[2]] @ self._z_trim
        self._w = np.zeros(F.shape[1])
        self._ne, self._cols = ne, cols
        self._Ainv = np.linalg.inv(est.A)  # exp(A Ts) and the identity: always invertible

    def _set_prior(self, prior: np.ndarray) -> None:
        """Make x(k|k-1) = prior for the next step (both code paths)."""
        self.estimator.x = np.array(prior, dtype=float)
        if self._F is not None:  # store x(k-1|k-1) such that A x + B du(k-1) = prior
            du = self.u_prev - self.u_trim
            self._x_post = self._Ainv @ (prior - self.estimator.B @ du)

    def prior_estimate(self) -> np.ndarray:
        """x(k|k-1) for the coming step: [x - x_trim (41); output disturbances]."""
        if self._F is None:
            return self.estimator.x.copy()
        return self.estimator.A @ self._x_post + self.estimator.B @ (self.u_prev - self.u_trim)

    @property
    def state_estimate(self) -> np.ndarray:
        """x(k|k) of the last step: [x - x_trim (41); output disturbances]."""
        return self._x_post.copy()

    def reset(self) -> None:
        """Back to the trim: estimate at trim, previous command u_trim, tick 0."""
        self.estimator.reset()
        self.u_prev = self.u_trim.copy()
        self._x_post = np.zeros(self.estimator.n + self.estimator.nd)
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
        prior_old = self.prior_estimate()
        old = self.estimator
        if est_ch:
            self._est_settings = updated(self._est_settings, est_ch)
            self.estimator = KalmanEstimator(self.Ad, self.Bd, self._est_settings)
        prior = np.zeros(self.estimator.n + self.estimator.nd)
        prior[: old.n] = prior_old[: old.n]
        if old.disturbances == self.estimator.disturbances:
            prior[old.n:] = prior_old[old.n:]
        if mpc_ch:
            self._mpc_settings = updated(self._mpc_settings, mpc_ch)
        self._build()
        self._set_prior(prior)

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
        F = self._F
        if F is not None:
            w = self._w
            c0, c1, c2, c3 = self._cols
            w[c0] = self._x_post
            w[c1] = self.u_prev
            if self._static_trim:
                w[c2] = z
                c = self._c_static
            else:
                w[c2] = z - self.trim_measurement(self.tick)
                c = self._c
            np.minimum(np.maximum(r, self._r_lo), self._r_hi, out=w[c3])
            finite = math.isfinite(float(w.sum()))  # NaN or inf in z or r
        else:
            finite = math.isfinite(float(z.sum() + r.sum()))
        if not finite:
            u = np.minimum(np.maximum(self.u_prev, self._u_min), self._u_max)
            if F is not None:  # skip the measurement update: x(k|k) = x(k|k-1)
                self._x_post = self.prior_estimate()
            else:
                self.estimator.predict(u - self.u_trim)
            self.u_prev = u
            self.tick += 1
            return u.copy(), StepInfo(0.0, 0, "invalid_input", True, 0.0, [],
                                      time.perf_counter() - t0)
        if F is not None:
            v = c + F @ w
            ne = self._ne
            self._x_post = v[:ne]
            f, lower, upper = self.mpc.assemble(v[ne:])
        else:
            r = np.minimum(np.maximum(r, self._r_lo), self._r_hi)
            xe = self.estimator.correct(z - self.trim_measurement(self.tick))
            self._x_post = xe.copy()
            f, lower, upper = self.mpc.vectors(xe, self.u_prev - self.u_trim, r)
        res = self.backend.solve(f, lower, upper)
        if res.ok:
            dz = res.z
            # safety net against solver round-off only: both limits are QP constraints
            du0 = np.minimum(np.maximum(dz[:N_INPUTS], self._du_min), self._du_max)
            u = np.minimum(np.maximum(self.u_prev + du0, self._u_min), self._u_max)
            slack = max(float(dz[-1]), 0.0) if self.mpc.soft else 0.0
            active = self.mpc.active_names(res.lam, slack)
            held = False
        else:
            u = np.minimum(np.maximum(self.u_prev, self._u_min), self._u_max)
            slack, active, held = float("nan"), [], True
        if F is None:
            self.estimator.predict(u - self.u_trim)
        self.u_prev = u
        self.tick += 1
        return u.copy(), StepInfo(res.solve_time_s, res.iterations, res.status, held, slack,
                                  active, time.perf_counter() - t0)
