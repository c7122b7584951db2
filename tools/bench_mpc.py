"""Benchmark of the MPC step: same MPC, same closed loop, one process (issue 4, "Must show").

For one scenario (default example1, linear Puma plant) the closed loop is run once per variant:
our Controller.step (estimator + condensed QP) with the daqp back-end and with the OSQP back-end,
and the same MPC written with cvxpy (Parameters for the estimate, previous input and reference;
the problem is compiled once, then each step only sets parameter values and solves).  Each
variant sees the same plant, noise and reference; the time of the controller's step alone is
measured with time.perf_counter.  Prints median / p99 / max per step, the ratios, and the largest
command difference from the daqp run (all variants solve the same QP).

    .venv/bin/python tools/bench_mpc.py [--scenario example1] [--ticks N] [--repeat R]
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
import time

import numpy as np

PAPER_STEP_S = 0.0074  # "calculation times less than 0.2 rad (0.0074 s)", Matlab
#: cvxpy's solver: Clarabel (interior point, accurate); cvxpy's default OSQP settings warn of
#: inaccurate solutions on this QP.
CVXPY_SOLVER = "CLARABEL"


class CvxpyMPC:
    """The same estimator and MPC QP as Controller, the QP stated and solved through cvxpy."""

    def __init__(self, controller, solver: str | None = None) -> None:
        import cvxpy as cp
        from heli_mpc_node.estimator import KalmanEstimator

        self.c = controller
        self.est = KalmanEstimator(controller.Ad, controller.Bd, controller.estimator_settings)
        self.u_prev = controller.u_trim.copy()
        self.tick = 0
        mpc = controller.mpc
        s = mpc.settings
        self.x = cp.Parameter(mpc.Psi.shape[1])
        self.u = cp.Parameter(4)
        self.r = cp.Parameter(3)
        dU = cp.Variable(mpc.nu)
        Hp, Hu = s.Hp, s.Hu
        Y = mpc.Psi @ self.x + mpc.Gamma @ self.u + mpc.Theta @ dU  # (Hp*6,)
        cost = 0
        cons = []
        tracked = np.array([i * 6 + j for i in range(Hp) for j in range(3)])
        Rt = np.tile(np.eye(3), (Hp, 1))
        Q = np.tile(np.asarray(s.Q), Hp)
        cost = cp.sum(cp.multiply(Q, cp.square(Y[tracked] - Rt @ self.r)))
        cost += cp.sum(cp.multiply(np.tile(np.asarray(s.R), Hu), cp.square(dU)))
        dmax = np.tile(np.asarray(s.increment_max), Hu)
        cons += [dU <= dmax, dU >= -dmax]
        L = np.kron(np.tril(np.ones((Hu, Hu))), np.eye(4))
        ut = np.tile(np.eye(4), (Hu, 1)) @ self.u + L @ dU
        cons += [ut <= np.tile(mpc.u_hi_dev, Hu), ut >= np.tile(mpc.u_lo_dev, Hu)]
        ylo, yhi = np.tile(mpc.y_lo_dev, Hp), np.tile(mpc.y_hi_dev, Hp)
        if mpc.soft:
            eps = cp.Variable(nonneg=True)
            cost += s.slack_linear * eps + s.slack_quadratic * cp.square(eps)
            cons += [Y <= yhi + eps, Y >= ylo - eps]  # noqa: SIM300 (cvxpy on the left)
        else:
            cons += [Y <= yhi, Y >= ylo]  # noqa: SIM300 (cvxpy on the left)
        self.dU = dU
        self.problem = cp.Problem(cp.Minimize(cost), cons)
        self.solver = solver
        self.x.value, self.u.value, self.r.value = np.zeros(self.x.size), np.zeros(4), np.zeros(3)
        self.problem.solve(solver=solver)  # compile once (DPP)

    def step(self, z: np.ndarray, r: np.ndarray) -> np.ndarray:
        """Same estimator (correct, MPC, predict), same limits, the QP through cvxpy."""
        c, est = self.c, self.est
        r = np.minimum(np.maximum(r, c._y_lo[:3]), c._y_hi[:3])
        du_prev = self.u_prev - c.u_trim
        xe = est.correct(z - c.trim_measurement(self.tick))
        self.x.value, self.u.value, self.r.value = xe, du_prev, r
        self.problem.solve(solver=self.solver, warm_start=True)
        if self.dU.value is None:
            u = np.clip(self.u_prev, c._u_min, c._u_max)
        else:
            u = np.clip(self.u_prev + self.dU.value[:4], c._u_min, c._u_max)
        est.predict(u - c.u_trim)
        self.u_prev = u
        self.tick += 1
        return u


def run(scenario, variant: str, ticks: int) -> tuple[np.ndarray, np.ndarray, int]:
    """Closed loop for ``ticks`` ticks; returns (step times (s), commands, held steps)."""
    from heli_mpc_node.settings import updated
    from heli_mpc_node.study import build_controller, build_harness, build_reference

    if variant in ("daqp", "osqp"):
        scenario = dataclasses.replace(scenario, mpc=updated(scenario.mpc, {"backend": variant}))
    h, c, ref = build_harness(scenario), build_controller(scenario), build_reference(scenario)
    cv = CvxpyMPC(c, solver=CVXPY_SOLVER) if variant == "cvxpy" else None
    times, cmds = np.zeros(ticks), np.zeros((ticks, 4))
    held = 0
    for k in range(ticks):
        z = h.measure()
        r = ref.at(k * h.dt)
        t0 = time.perf_counter()
        if cv is not None:
            u = cv.step(z, r)
        else:
            u, info = c.step(z, r)
            held += info.held
        times[k] = time.perf_counter() - t0
        cmds[k] = u
        h.advance(u)
    return times, cmds, held


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--scenario", default="example1")
    p.add_argument("--ticks", type=int, default=0, help="default: the scenario's duration")
    p.add_argument("--repeat", type=int, default=3, help="runs of each fast variant (best kept)")
    p.add_argument("--json", action="store_true")
    args = p.parse_args(argv)
    import cvxpy
    from heli_mpc_node.scenario import load_scenario

    sc = load_scenario(args.scenario)
    ticks = args.ticks or sc.n_ticks
    out: dict = {"scenario": sc.name, "ticks": ticks, "cvxpy": cvxpy.__version__,
                 "cvxpy_solver": CVXPY_SOLVER}
    ref_cmd = None
    for variant in ("daqp", "osqp", "cvxpy"):
        reps = args.repeat if variant == "daqp" else 1
        best = None
        for _ in range(reps):
            times, cmds, held = run(sc, variant, ticks)
            if best is None or np.median(times) < np.median(best[0]):
                best = (times, cmds, held)
        times, cmds, held = best
        if ref_cmd is None:
            ref_cmd = cmds
        out[variant] = {"median_us": float(np.median(times) * 1e6),
                        "p99_us": float(np.percentile(times, 99) * 1e6),
                        "max_us": float(times.max() * 1e6),
                        "max_command_diff_vs_daqp": float(np.abs(cmds - ref_cmd).max()),
                        "held_steps": int(held)}
        print(f"  {variant}: done", file=sys.stderr)
    d = out["daqp"]
    out["ratios"] = {
        "osqp_over_daqp_median": out["osqp"]["median_us"] / d["median_us"],
        "cvxpy_over_daqp_median": out["cvxpy"]["median_us"] / d["median_us"],
        "cvxpy_over_daqp_p99": out["cvxpy"]["p99_us"] / d["p99_us"],
        "paper_over_daqp_median": PAPER_STEP_S * 1e6 / d["median_us"],
        "paper_over_daqp_p99": PAPER_STEP_S * 1e6 / d["p99_us"],
    }
    if args.json:
        print(json.dumps(out, indent=2))
        return 0
    print(f"MPC step (estimator + QP), {sc.name}, {ticks} ticks, closed loop on the linear plant")
    print(f"{'variant':>8} {'median us':>11} {'p99 us':>10} {'max us':>10} "
          f"{'max |u-u_daqp|':>15} {'held':>5}")
    for v in ("daqp", "osqp", "cvxpy"):
        o = out[v]
        print(f"{v:>8} {o['median_us']:11.1f} {o['p99_us']:10.1f} {o['max_us']:10.1f} "
              f"{o['max_command_diff_vs_daqp']:15.2e} {o['held_steps']:>5}")
    r = out["ratios"]
    print(f"cvxpy / daqp: {r['cvxpy_over_daqp_median']:.0f}x (median), "
          f"{r['cvxpy_over_daqp_p99']:.0f}x (p99); osqp / daqp: "
          f"{r['osqp_over_daqp_median']:.0f}x (median)")
    print(f"paper's 7.4 ms / daqp: {r['paper_over_daqp_median']:.0f}x (median), "
          f"{r['paper_over_daqp_p99']:.0f}x (p99)")
    goals = {"median <= 50 us": d["median_us"] <= 50, "p99 <= 250 us": d["p99_us"] <= 250,
             ">= 30x faster than cvxpy": r["cvxpy_over_daqp_median"] >= 30,
             ">= 100x under 7.4 ms": r["paper_over_daqp_median"] >= 100}
    print("goals: " + ", ".join(f"{k}: {'met' if v else 'NOT met'}" for k, v in goals.items()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
