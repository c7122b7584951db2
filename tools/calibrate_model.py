"""Reproducible fit of the unpublished Puma values of the `paper` configuration.

Fits (least squares, scipy.optimize.least_squares, log-parameters) the values nobody published
(model_data.md "-" rows) to the paper's eq. 25 trims at hover and 80 kt, each residual divided by
its tolerance (hover controls, attitude and beta_c 0.005 rad, the other angles 0.01 rad, bending
and lag 0.005 rad): the hover point is weighted up because the MPC examples 1-3 fly there.
Left out of the fit, with the reason (see tests/model/test_validation.py and the report):
phi_A and beta_s in hover: the printed lateral trim implies a tail-rotor thrust of about 0.4 kN,
a tenth of what the printed torque balance needs (model_data.md note 6), so no physical parameter
set reaches both.

Stage 1 (before the trims): the blade segment lengths (segment_fraction_1, _2) are fitted to the
cyclic columns of the appendix B_p at hover (root flap, lag, segment 2 and 3 rate rows), which
depend on the blade's mass and aerodynamic distribution only.  The paper's B_p has the same
collective and cyclic effectiveness (0.39), which only a frozen inflow gives, so this fit uses
frozen-inflow B (linearize(..., inflow="frozen")).

bend_spring_1 is held, not fitted: the trim fit is flat in it (sum of squared scaled residuals
41.6 at the 2e6 N m/rad bound, 42.5 at 3e5, 44.4 at 1e5, the others refitted), and the stiff
optimum puts a bending mode at ~15/rev that forces 8 RK4 substeps per tick; 1e5 gives bending
modes at 2.5-8.3 /rev (fixed frame) and a stable 4-substep RK4.

Stage 3 (--modes-only): fuselage lift factor, height, pressure drag and the tail hub drag fitted
to a Table 1 column (the paper's "our model" column for `paper`, Padfield's for `padfield`).

Usage:  python tools/calibrate_model.py [--config paper|padfield] [--write] [--max-nfev N]
        [--modes-only]
With --write, the fitted values go into config/helicopter/puma_<config>.yaml with the source
"calibrated: tools/calibrate_model.py (eq. 25 trims), residual ...".
"""

from __future__ import annotations

import argparse
import re
import sys
import time

import numpy as np
import yaml
from heli_plant_node.errors import ModelError
from heli_plant_node.paper_data import paper_file
from heli_plant_node.params import load_helicopter, resolve_config_path
from scipy.optimize import least_squares

from heli_plant_node import trim as trim_mod

TARGETS_FILE = paper_file("validation_targets.yaml")
#: fitted parameter -> (lower, upper) bounds
FIT = {
    "hub_x": (-0.5, 0.5),
    "lag_spring": (1e3, 2e6),
    "bend_spring_2": (2e4, 2e6),
    "tail_thrust_gain": (5e3, 2e5),
    "fuselage_cd_friction": (1e-3, 0.5),
}
LINEAR = {"hub_x"}
#: eq. 24 names used as targets, with tolerance (rad or m/s)
TARGETS = {
    "hover": {
        "theta_0": 0.005,
        "theta_c": 0.005,
        "theta_s": 0.005,
        "theta_T": 0.005,
        "theta_A": 0.005,
        "beta_0": 0.01,
        "beta_c": 0.005,
        "beta2_0": 0.005,
        "beta3_0": 0.005,
        "zeta_0": 0.005,
    },
    "level_80kt": {
        "theta_0": 0.01,
        "theta_s": 0.01,
        "theta_T": 0.01,
        "theta_A": 0.01,
        "beta_0": 0.01,
        "beta_c": 0.01,
        "beta2_0": 0.005,
        "beta3_0": 0.005,
        "zeta_0": 0.005,
    },
}
CONDITIONS = {"hover": "hover", "level_80kt": "level:80kt"}


def _targets() -> tuple[list[str], dict]:
    data = yaml.safe_load(TARGETS_FILE.read_text())
    return data["trim_unknowns"], data["trims"]


class Fit:
    def __init__(self, config: str) -> None:
        self.config = config
        self.base = load_helicopter(config)
        self.names, self.trims = _targets()
        self.guess: dict[str, np.ndarray] = {}
        self.calls = 0

    def to_params(self, v: np.ndarray):
        values = {}
        for (k, _), x in zip(FIT.items(), v):
            values[k] = float(x) if k in LINEAR else float(np.exp(x))
        return self.base.replace(**values)

    def x0(self) -> np.ndarray:
        return np.array(
            [getattr(self.base, k) if k in LINEAR else np.log(getattr(self.base, k)) for k in FIT]
        )

    def bounds(self):
        lo = [b[0] if k in LINEAR else np.log(b[0]) for k, b in FIT.items()]
        hi = [b[1] if k in LINEAR else np.log(b[1]) for k, b in FIT.items()]
        return np.array(lo), np.array(hi)

    def trims_for(self, params) -> dict:
        out = {}
        for key, cond in CONDITIONS.items():
            if key in self.guess:
                res, z = trim_mod.solve_trim(params, cond, self.guess[key])
            else:
                trim_mod._CACHE.clear()
                res = trim_mod.trim(params, cond)
                z = res.extra["unknowns"]
            self.guess[key] = z
            out[key] = res
        return out

    def residuals(self, v: np.ndarray) -> np.ndarray:
        self.calls += 1
        params = self.to_params(v)
        try:
            results = self.trims_for(params)
        except ModelError:
            return np.full(sum(len(t) for t in TARGETS.values()), 1e3)
        r = []
        for key, tol in TARGETS.items():
            ours = results[key].eq24_vector()
            paper = np.array(self.trims[key])
            for name, t in tol.items():
                i = self.names.index(name)
                r.append((ours[i] - paper[i]) / t)
        return np.array(r)


B_ROWS = ((12, 1), (14, 2), (20, 1), (22, 2), (28, 1), (30, 2), (36, 1), (38, 2))


def fit_segments(base) -> tuple[dict, np.ndarray]:
    """Stage 1: segment fractions from the hover appendix B_p (frozen inflow)."""
    from heli_plant_node.paper_data import appendix_b
    from heli_plant_node.states import nondimensional_scale

    from heli_plant_node import model

    trim_mod._CACHE.clear()
    r = trim_mod.trim(base, "level:1kt")
    lam = r.inflow["lambda0"]
    b_paper = appendix_b("hover_1kt")

    def resid(v):
        p = base.replace(segment_fraction_1=float(v[0]), segment_fraction_2=float(v[1]))
        s = nondimensional_scale(p.omega, p.radius)
        out = []
        for j in (1, 2):
            up, um = r.u_trim.copy(), r.u_trim.copy()
            up[j] += 1e-5
            um[j] -= 1e-5
            az = model.azimuths(p)
            d = (
                model.evaluate(p, r.x_trim, up, az, True, lambda_fixed=lam).xdot
                - model.evaluate(p, r.x_trim, um, az, True, lambda_fixed=lam).xdot
            ) / 2e-5
            out.append(s * d / p.omega)
        b = np.stack(out, -1)
        return np.array([b[i, j - 1] / b_paper[i, j] - 1.0 for i, j in B_ROWS])

    sol = least_squares(resid, [0.34, 0.33], bounds=([0.1, 0.1], [0.7, 0.6]))
    return {"segment_fraction_1": float(sol.x[0]), "segment_fraction_2": float(sol.x[1])}, sol.fun


def write_yaml(config: str, values: dict, note: str) -> None:
    path = resolve_config_path(config)
    text = path.read_text()
    for key, val in values.items():
        line = re.search(rf"^  {key}: \{{.*\}}$", text, flags=re.M)
        unit = yaml.safe_load(line.group(0))[key]["unit"]
        num = repr(float(f"{val:.6g}"))  # always with a '.', so YAML reads a float
        new = f'  {key}: {{value: {num}, unit: "{unit}", source: "calibrated: {note}"}}'
        text = text[: line.start()] + new + text[line.end() :]
    path.write_text(text)


#: stage 3 (--modes): fuselage and tail values fitted to a Table 1 column
MODE_FIT = {
    "fuselage_lift_factor": (-1.0, 1.0),
    "fuselage_height": (1.5, 3.0),
    "fuselage_cd_pressure": (0.05, 1.5),
    "tail_hub_drag_area": (0.01, 1.0),
}


class ModeFit:
    """Table 1 column (``ours`` for paper, ``padfield`` for padfield): frequency errors / 0.15,
    damping-ratio errors / 0.05 (real modes: relative error / 0.15), matched by assignment."""

    def __init__(self, base, column: str) -> None:
        self.base = base
        self.column = column
        self.table = yaml.safe_load(TARGETS_FILE.read_text())["table1_modes_rad_s"]
        self.guess: dict = {}
        self.calls = 0

    def to_params(self, v):
        return self.base.replace(**{k: float(x) for k, x in zip(MODE_FIT, v)})

    def residuals(self, v) -> np.ndarray:
        from heli_plant_node.linearize import linearize
        from heli_plant_node.validation import flight_modes, match_modes

        self.calls += 1
        params = self.to_params(v)
        out = []
        for key, cond in CONDITIONS.items():
            try:
                if key in self.guess:
                    res, z = trim_mod.solve_trim(params, cond, self.guess[key])
                else:
                    res = trim_mod.trim(params, cond)
                    z = res.extra["unknowns"]
                self.guess[key] = z
                eig = flight_modes(linearize(params, res, check=False))
            except ModelError:
                return np.full(20, 1e2)
            for m in match_modes(eig, self.table[key][self.column]):
                t, o = m.target, m.ours
                if abs(t.imag) > 0:
                    out += [
                        (abs(o) / abs(t) - 1) / 0.15,
                        (-o.real / abs(o) + t.real / abs(t)) / 0.05,
                    ]
                else:
                    out += [(abs(o) * np.sign(o.real) / t.real - 1) / 0.15, o.imag / abs(t) / 0.15]
        return np.array(out)


def fit_modes(base, column: str, max_nfev: int):
    fit = ModeFit(base, column)
    x0 = np.clip(
        [getattr(base, k) for k in MODE_FIT],
        [b[0] for b in MODE_FIT.values()],
        [b[1] for b in MODE_FIT.values()],
    )
    r0 = fit.residuals(x0)
    sol = least_squares(
        fit.residuals,
        x0,
        bounds=([b[0] for b in MODE_FIT.values()], [b[1] for b in MODE_FIT.values()]),
        diff_step=1e-2,
        max_nfev=max_nfev,
    )
    return fit.to_params(sol.x), r0, sol


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", default="paper")
    ap.add_argument("--write", action="store_true")
    ap.add_argument("--max-nfev", type=int, default=60)
    ap.add_argument(
        "--modes-only",
        action="store_true",
        help="only stage 3: fuselage/tail values to Table 1 (paper: 'ours', padfield: 'padfield')",
    )
    args = ap.parse_args(argv)
    t0 = time.perf_counter()
    if args.modes_only:
        column = "padfield" if args.config == "padfield" else "ours"
        params, r0, sol = fit_modes(load_helicopter(args.config), column, args.max_nfev)
        print(f"stage 3: Table 1 '{column}' column, {time.perf_counter() - t0:.1f} s")
        print(f"cost: start {np.sum(r0**2):.2f} -> {np.sum(sol.fun**2):.2f}")
        values = {k: getattr(params, k) for k in MODE_FIT}
        for k, v in values.items():
            print(f"  {k:24s} -> {v:.6g}")
        print("scaled residuals:", " ".join(f"{r:+.2f}" for r in sol.fun))
        if args.write:
            rms = float(np.sqrt(np.mean(sol.fun**2)))
            note = f"tools/calibrate_model.py --modes-only, Table 1 {column}, rms {rms:.2f}"
            write_yaml(args.config, values, note)
        return 0
    seg, seg_res = fit_segments(load_helicopter(args.config))
    print("stage 1: segment fractions from appendix B_p (hover, frozen inflow):")
    for k, v in seg.items():
        print(f"  {k:24s} -> {v:.4f}")
    print("  relative B errors:", " ".join(f"{r:+.3f}" for r in seg_res))
    if args.write:
        rms = float(np.sqrt(np.mean(seg_res**2)))
        write_yaml(
            args.config,
            seg,
            f"tools/calibrate_model.py, appendix B_p hover, rms rel. error {rms:.3f}",
        )
    fit = Fit(args.config)
    fit.base = fit.base.replace(**seg)
    r0 = fit.residuals(fit.x0())
    sol = least_squares(
        fit.residuals,
        fit.x0(),
        bounds=fit.bounds(),
        diff_step=1e-3,
        max_nfev=args.max_nfev,
        x_scale=1.0,
    )
    params = fit.to_params(sol.x)
    print(
        f"calibration of {args.config}: {fit.calls} evaluations, {time.perf_counter() - t0:.1f} s"
    )
    print(
        f"cost (sum of squared scaled residuals): start {np.sum(r0**2):.3f} -> {2 * sol.cost:.3f}"
    )
    values = {k: getattr(params, k) for k in FIT}
    for k, v in values.items():
        print(f"  {k:24s} {getattr(fit.base, k):12.6g} -> {v:12.6g}")
    print("scaled residuals (ours - eq. 25) / tolerance:")
    names = [f"{c}:{n}" for c, t in TARGETS.items() for n in t]
    for n, r in zip(names, sol.fun):
        print(f"  {n:22s} {r:+8.3f}")
    if args.write:
        rms = float(np.sqrt(np.mean(sol.fun**2)))
        write_yaml(
            args.config,
            values,
            f"tools/calibrate_model.py, eq. 25 trims, rms scaled residual {rms:.2f}",
        )
        print(f"written to {resolve_config_path(args.config)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
