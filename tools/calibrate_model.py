"""Reproducible fit of the unpublished Puma values of the `paper` configuration.

Stages, in the order the default run does them: 1 (blade structure), 2 (trims), 2b (trims and
Table 1).

Stage 2 fits (least squares, scipy.optimize.least_squares, log-parameters) the values nobody
published (model_data.md "-" rows: hub x, lag spring, outer bending spring, K_T, fuselage skin
friction, tailplane incidence) to the paper's eq. 25 trims at hover and 80 kt, each residual
divided by its tolerance (hover controls, attitude and beta_c 0.005 rad, the other angles
0.01 rad, bending and lag 0.005 rad): the hover point is weighted up because the MPC examples
1-3 fly there.
Left out of the fit: phi_A and beta_s (hover and 80 kt) and the 80 kt theta_c, so that the
lateral trim is evidence, not a fit.  With the free-body hub of physics (`--set
lag_reaction_blades=4 --set lag_profile_drag=1`: K_T 38.9 kN/rad, stage 2 cost 37.4, Table 1 6
of 10 with the YAML's stage 2b values, 8 after its own stage 2b) the printed lateral trim, which
implies a tail side force of ~0.7 kN, cannot be met together with the printed yaw trim
(model_data.md note 6).  With `paper`'s hub taking one blade's lag reaction and lag rows without
delta_0 (the YAML; 2026-12-17) the fit gives K_T 7.8 kN/rad, stage 2 cost 3.1 and all 24 eq. 25
entries met (tests/model/test_validation.py, FREE_BODY_HUB).

Stage 1 (before the trims, fit_blade): the blade structure (segment lengths, hinge offset, inner
bending spring and damper, lag damper, drag rise) is fitted to the cyclic columns of the hover
appendix B_p and to the readable 40 kt appendix A_p rotor rows (config/paper/appendix_A_rows.yaml),
with the inflow frozen as the paper's matrices imply.  Result for `paper` (the paper's segment
equations, segment_outboard_loads = 0, and its inflow distribution, wake_skew_azimuthal = 0):
segments of 0.334 / 0.335 / 0.331, no hinge offset, bend_spring_1 1.89e5 N m/rad, bend_damper_1
697 N m s/rad, lag_damper 1450 N m s/rad, drag_rise 0.026 (with the free-body hub 1294 and
0.035; 0.055 before stage 2b's fuselage crossflow drag changed the hover trim the lag rows
depend on).  The same fit with the exact
segment equations leaves the root-flap stiffness and damping 20-25 % off (cost 0.11 against
0.0001 in a 3-segment hand model).

The inflow distribution was chosen by its fit (2026-12-14): with eq. 10's lambda_c applied as
Pitt-Peters' lambda_c (r/R) cos(psi) the trim fit ends at cost 26.1, with the 80 kt collective
0.221 and a disc tilted 0.02 rad forward (printed 0.249 and level) and the 40 kt B_p lag
diagonals 45 % low; with lambda_c r/R on every azimuth ("linearly distributed along the blade")
it ends at 16.4 with both 80 kt values and the lag diagonals within tolerance (the 40 kt lag
cross terms then go from +3 % to -13 %; -18 % after stage 2b, and +5 / +4 % with the tailplane
in the rotor downwash, tail.wake_immersion; -1 / -2 % with the one-blade lag reaction of
2026-12-17; -4 / -6 % with the fitted fuselage line; +1 / -1 % with the fitted hub lever).

Stage 2b (`paper`; alone: --table1-only): the fuselage crossflow drag c_dp of eq. 12, the fin
area, the fuselage reference line of eq. 15 and the hub height (TABLE1_FIT), with stage 2's
values but the outer bending spring (TABLE1_TRIM_KEYS), fitted to Table 1 "our model" (inflow
frozen), the eq. 25 trims and the appendix B_p entries above 1e-2 together, Cauchy loss; stage
2 is its starting point, so a default run moves stage 2's values and 2b moves them back (the
YAML is 2b's).  The fin: the paper's text lists no empennage, but its 40 kt A_p q row needs
Padfield's tailplane (in the YAML unfitted) and its 80 kt Dutch roll more directional stiffness
than Padfield's fin gives.  The fuselage line (x_F, z_F, unpublished; assumed before through
the cg, 5 m to the nose): where the crossflow forces act.  The hub height: the lever of the
rotor forces about the cg, which the paper does not print (Padfield's Puma: 2.157 m, grade C,
kept in `padfield`).  Result (2026-12-17, the YAML; five default runs converge): the hub 1.02 m
above the cg, c_dp 1.2 on its upper bound, fin 2.66 m^2, x_F 3.5 m on its bound, z_F 0.28 m
below the cg, tailplane incidence -0.037 rad; Table 1 10 of 10, eq. 25 24 of 24, B_p 34 of 34.
With Padfield's hub height and the rest as fitted, 6 of 10: Table 1 asks for about 0.7 of the
roll damping and dihedral our rotor makes at 2.157 m, and the lever is where they are made;
the printed numbers that prefer 2.157 m (the A_p q row's lag-rate entry, the bending rows'
rate entries, the hover lateral trim) are in the report and pinned in
tests/model/test_validation.py.  The outer bending spring stays stage 2's (the printed
bending).  Tests
(tests/model/test_calibration.py): the YAML is a fixed point of the default run; from
seventeen values reset to neutral numbers (the hub at 2.157 m), four default runs with --write
find it again within 1e-3 (slow; the drag rise, a flat direction of stage 1, within 5e-4).

Stage 3 (--modes-only): fuselage lift factor, height, pressure drag and the tail hub drag fitted
to a Table 1 column (the paper's "our model" column for `paper`, Padfield's for `padfield`).

Stage 4 (--joint): every unpublished or C/D-graded value (JOINT_FIT, with physical bounds) fitted
to eq. 25 and Table 1 at once; the paper's column is compared with frozen-inflow eigenvalues (see
JointFit).  Result for `paper` (2026-12-17, `--joint --max-nfev 60`, not written to the YAML):
cost 8.10 -> 6.83, Table 1 10 of 10, eq. 25 no miss, every B_p entry, the hub 1.00 m above the
cg (stage 2b: 1.02 m), but with eight values on a bound (the lag damper 1000 N m s/rad, the tail
arm 9.5 m, height 1.0 m and hub drag area 0.02 m^2, the fuselage height 2.6 m, x_F, c_dp and
the hinge offset 0), so the YAML keeps the staged fit.  With --with-bp (the B_p entries above
1e-2 in the fit) and --set hub_height=2.157 (held values are not fitted): 7 of 10, all 34 B_p
entries, the lag damper on its bound (cost 20.75; before the hub was fitted, the same minimum
came from six of eight random starts, --starts 8 --seed 2).  Before the hub's bounds were
opened below 1.8 m no fit met the 80 kt roll subsidence; with the hub held (--with-bp, from
that YAML) the count rises as the lever falls: 2.157 m 7, 2.0 m 8, 1.6 m 9, 1.0 m 10 of 10,
0.5 m 8 (the free and held runs: tests/model/test_calibration.py, slow).  The YAML keeps
stages 1, 2 and 2b.

--scan KEY=V1,V2,...: the Table 1 counts for each value of one parameter; --set KEY=VALUE holds a
value other than the YAML's during a fit (stage 4 leaves a held value out of its fitted ones).

Usage:  python tools/calibrate_model.py [--config paper|padfield] [--write] [--max-nfev N]
        [--modes-only | --joint [--inflow frozen|eliminated] [--with-bp] [--starts N --seed S]
        | --scan KEY=V1,V2,...]
        [--set KEY=VALUE ...]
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
from heli_plant_node.errors import ConfigError, ModelError
from heli_plant_node.mode_matching import mode_residuals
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
    "tailplane_incidence": (-0.1, 0.1),  # +-6 deg: assumed range, a few degrees either way
}
LINEAR = {"hub_x", "tailplane_incidence"}
#: the position of eq. 15's fuselage reference line (x_F, z_F: cg to the nose, unpublished;
#: assumed bounds: the cg in the front half of the 14.06 m body, the line within 1 m of the cg),
#: which moves the crossflow forces' moments (and the hover pitch trim with the download)
FUSELAGE_LINE = {"fuselage_nose_x": (3.5, 6.5), "fuselage_nose_z": (-1.0, 1.0)}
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


#: values held by --set (applied to every configuration this script loads)
_HELD: dict[str, float] = {}


def _load(config: str):
    return load_helicopter(config, **_HELD)


class Fit:
    def __init__(self, config: str) -> None:
        self.config = config
        self.base = _load(config)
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


#: stage 1: blade structure, fitted to the appendix B_p (hover) and A_p rows (40 kt)
BLADE_FIT = {
    "segment_fraction_1": (0.1, 0.6),  # each segment 10-60 % of the blade (three segments)
    "segment_fraction_2": (0.1, 0.6),
    "hinge_offset": (0.0, 0.6),  # e/R <= 0.08; model_data.md about 0.033-0.038 R
    "bend_spring_1": (2e4, 2e6),  # as bend_spring_2 in FIT (1e5 gave bending modes 2.5-8.3/rev)
    "bend_damper_1": (0.0, 1e4),
    "lag_damper": (0.0, 2e4),  # up to ~100 % of critical for the lag mode
    "drag_rise": (0.0, 1.0),  # model_data.md: 0.2-0.4 fits c_d = delta0 + delta2 alpha^2
}


def fit_blade(base) -> tuple[dict, np.ndarray]:
    """Stage 1: segment lengths, hinge offset, inner bending spring and damper, lag damper.

    Targets: the cyclic columns of the hover appendix B_p (B_ROWS) and every readable 40 kt A_p
    entry of the rotor rows (paper_data.appendix_a_rows), both with the inflow frozen as the
    paper's matrices imply.  These depend on the blade's mass, stiffness and aerodynamic
    distribution only.  Result for `paper`: see the module docstring; the six residuals beyond
    0.05 are the u, p and q columns of the segment rows and zeta_s_dot / beta_c (up to 0.10).
    With the exact segment equations (= 1) the same fit leaves the root-flap stiffness and
    damping 20-25 % off.
    """
    from heli_plant_node.linearize import linearize
    from heli_plant_node.paper_data import appendix_a_rows, appendix_b
    from heli_plant_node.states import STATE_NAMES

    b_paper = appendix_b("hover_1kt")
    a_paper = [
        (STATE_NAMES.index(r), STATE_NAMES.index(c), v)
        for r, cols in appendix_a_rows("level_40kt").items()
        if r not in ("u", "v", "w", "p", "q", "r")
        for c, v in cols.items()
    ]
    keys = list(BLADE_FIT)
    lo = np.array([BLADE_FIT[k][0] for k in keys])
    hi = np.array([BLADE_FIT[k][1] for k in keys])
    scale = np.maximum(np.abs(hi), 1e-9)

    def resid(v):
        p = base.replace(**{k: float(x) for k, x in zip(keys, v * scale)})
        if p.segment_fraction_1 + p.segment_fraction_2 >= 0.95:
            return np.full(len(B_ROWS) + len(a_paper), 10.0)
        trim_mod._CACHE.clear()
        b = linearize(p, trim_mod.trim(p, "level:1kt"), inflow="frozen", check=False)
        a = linearize(p, trim_mod.trim(p, "level:40kt"), inflow="frozen", check=False)
        bn, an = b.nondimensional()[1], a.nondimensional()[0]
        out = [bn[i, j] / b_paper[i, j] - 1.0 for i, j in B_ROWS]
        out += [(an[i, j] - v) / max(abs(v), 0.3) for i, j, v in a_paper]
        return np.array(out)

    x0 = np.clip([getattr(base, k) for k in keys], lo, hi) / scale
    sol = least_squares(resid, x0, bounds=(lo / scale, hi / scale), diff_step=1e-3)
    # a value within 1e-6 of its bound's span is on the bound (the hinge offset: 0, not 5e-10)
    x = sol.x * scale
    span = np.where(np.isfinite(hi - lo), hi - lo, 0.0)
    x = np.where(np.abs(x - lo) < 1e-6 * span, lo, x)
    x = np.where(np.abs(x - hi) < 1e-6 * span, hi, x)
    return {k: float(v) for k, v in zip(keys, x)}, sol.fun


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


#: stage 3 additions per configuration (padfield: the tail-rotor inflow of tail.py, bounded by its
#: blade element + momentum estimate)
MODE_EXTRA = {"padfield": {"tail_thrust_velocity_gain": (0.0, 273.0)}}


class ModeFit:
    """Table 1 column (``ours`` for paper, ``padfield`` for padfield): frequency errors / 0.15,
    damping-ratio errors / 0.05 (real modes: relative error / 0.15), matched by assignment."""

    def __init__(self, base, column: str, keys: dict | None = None) -> None:
        self.base = base
        self.column = column
        self.keys = MODE_FIT if keys is None else keys
        self.table = yaml.safe_load(TARGETS_FILE.read_text())["table1_modes_rad_s"]
        self.guess: dict = {}
        self.calls = 0

    def to_params(self, v):
        return self.base.replace(**{k: float(x) for k, x in zip(self.keys, v)})

    def residuals(self, v) -> np.ndarray:
        from heli_plant_node.linearize import linearize
        from heli_plant_node.validation import flight_modes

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
            out += list(mode_residuals(eig, self.table[key][self.column]))
        return np.array(out)


def fit_modes(base, column: str, max_nfev: int):
    keys = {**MODE_FIT, **MODE_EXTRA.get(base.name, {})}
    fit = ModeFit(base, column, keys)
    lo, hi = [b[0] for b in keys.values()], [b[1] for b in keys.values()]
    x0 = np.clip([getattr(base, k) for k in keys], lo, hi)
    r0 = fit.residuals(x0)
    sol = least_squares(fit.residuals, x0, bounds=(lo, hi), diff_step=1e-2, max_nfev=max_nfev)
    return fit.to_params(sol.x), r0, sol


#: the hub height's bounds in stages 2b and 4: the lever of the rotor forces about the cg,
#: searched from about a quarter of Padfield's 2.157 m (model_data.md, grade C) up to +10 %
HUB_LEVER = (0.5, 2.4)
#: stage 4 (--joint): bounds of every value that is unpublished (grade "-") or only graded C/D
JOINT_FIT = {
    "hinge_offset": (0.0, 0.4),  # e/R <= 0.053; 0 is Padfield's centre-spring rotor
    "hub_height": HUB_LEVER,  # model_data.md 2.157 / 2.186 (C)
    "hub_x": (-0.5, 0.5),
    "lag_spring": (1e3, 2e6),
    "lag_damper": (1e3, 1e4),  # about 6-50 % of critical for the lag mode
    "bend_spring_2": (2e4, 2e6),
    "tail_thrust_gain": (5e3, 2e5),
    "tail_arm": (8.5, 9.5),  # model_data.md about 9.0 (C)
    "tail_height": (1.0, 2.0),  # model_data.md about 1.5-1.6 (C)
    "tail_hub_drag_area": (0.02, 0.5),  # Prouty order 0.1 m^2
    "fuselage_cd_friction": (3e-3, 0.2),
    "fuselage_cd_pressure": (0.1, 1.2),
    "fuselage_height": (2.3, 2.6),  # model_data.md 2.3-2.6
    "fuselage_lift_factor": (-1.0, 1.0),
    **FUSELAGE_LINE,
    "fin_area": (0.5, 4.0),
    "tailplane_incidence": FIT["tailplane_incidence"],
}
#: added for `padfield`: its empennage lift slopes and the tail-rotor inflow (tail.py; upper
#: bound: the blade element + momentum estimate)
JOINT_EXTRA = {
    "padfield": {
        "tail_thrust_velocity_gain": (0.0, 273.0),
        "tailplane_lift_slope": (2.0, 6.0),
        "fin_lift_slope": (2.0, 6.0),
    }
}
#: fitted on a log scale (positive, spanning decades)
JOINT_LOG = {
    "lag_spring",
    "lag_damper",
    "bend_spring_2",
    "tail_thrust_gain",
    "tail_hub_drag_area",
    "fuselage_cd_friction",
}


class JointFit:
    """Stage 4: eq. 25 trims (Fit's tolerances) and a Table 1 column (ModeFit's scaling) at once.

    The paper's 'ours' column is compared with frozen-inflow eigenvalues: the paper's B_p (equal
    collective and cyclic flap effectiveness) and its hover heave mode (-1.154, ours frozen -1.20,
    eliminated -0.32) both say its linearisation held lambda_0 fixed.  Padfield's column is
    compared with the eliminated (quasi-steady) inflow, as in his derivatives (heave -0.326)."""

    def __init__(
        self, config: str, column: str, inflow: str, keys: dict, trims: bool, with_b: bool = False
    ) -> None:
        self.trim_fit = Fit(config)
        self.modes = ModeFit(self.trim_fit.base, column)
        self.inflow = inflow
        self.keys = keys
        self.use_trims = trims
        self.with_b = with_b  # the appendix B_p entries above 1e-2 too, each over 10 %
        self.calls = 0
        self.best: tuple[float, np.ndarray] | None = None

    def to_params(self, v):
        vals = {k: float(np.exp(x)) if k in JOINT_LOG else float(x) for k, x in zip(self.keys, v)}
        return self.trim_fit.base.replace(**vals)

    def scale(self, values: list[float]) -> np.ndarray:
        return np.array([np.log(x) if k in JOINT_LOG else x for k, x in zip(self.keys, values)])

    def bounds(self):
        lo = self.scale([b[0] for b in self.keys.values()])
        hi = self.scale([b[1] for b in self.keys.values()])
        return lo, hi

    def start(self) -> np.ndarray:
        """The base values of the fitted keys, scaled and clipped into the bounds."""
        lo, hi = self.bounds()
        return np.clip(self.scale([getattr(self.trim_fit.base, k) for k in self.keys]), lo, hi)

    def solve(self, max_nfev: int, x0: np.ndarray | None = None, **least_squares_options):
        """scipy least_squares from x0 (default start()) within the bounds (options: loss,
        f_scale)."""
        return least_squares(
            self.residuals,
            self.start() if x0 is None else x0,
            bounds=self.bounds(),
            diff_step=1e-2,
            max_nfev=max_nfev,
            **least_squares_options,
        )

    def residuals(self, v) -> np.ndarray:
        from heli_plant_node.linearize import linearize
        from heli_plant_node.validation import flight_modes

        self.calls += 1
        params = self.to_params(v)
        n_trim = sum(len(t) for t in TARGETS.values()) if self.use_trims else 0
        n_b = N_B_ENTRIES if self.with_b else 0
        try:
            results = self.trim_fit.trims_for(params)
            eigs = {
                key: flight_modes(linearize(params, res, check=False, inflow=self.inflow))
                for key, res in results.items()
            }
            b_errors = b_frozen_errors(params) if self.with_b else []
        except ModelError:
            return np.full(n_trim + 20 + n_b, 1e2)  # 5 modes x 2 x 2 conditions
        out = []
        if self.use_trims:
            for key, tol in TARGETS.items():
                ours = results[key].eq24_vector()
                paper = np.array(self.trim_fit.trims[key])
                out += [
                    (ours[self.trim_fit.names.index(n)] - paper[self.trim_fit.names.index(n)]) / t
                    for n, t in tol.items()
                ]
        for key in CONDITIONS:
            out += list(mode_residuals(eigs[key], self.modes.table[key][self.modes.column]))
        out += [e / 0.1 for e in b_errors]
        r = np.array(out)
        cost = float(np.sum(r**2))
        if self.best is None or cost < self.best[0]:
            self.best = (cost, np.array(v, dtype=float))
            print(f"  [{self.calls}] cost {cost:.2f}", flush=True)
        return r


#: the appendix B_p entries above 1e-2 (hover 1 kt and 40 kt): the B check of the validation
N_B_ENTRIES = 34


def b_frozen_errors(params) -> list[float]:
    """Relative errors of our B (inflow frozen) against the appendix B_p entries above 1e-2."""
    from heli_plant_node.validation import b_comparison

    return [e["frozen_error"] for v in b_comparison(params).values() for e in v]


def fit_joint(
    config: str,
    column: str,
    inflow: str,
    trims: bool,
    max_nfev: int,
    with_b: bool = False,
    starts: int = 0,
    seed: int = 0,
):
    """Stage 4 over JOINT_FIT (and JOINT_EXTRA), less the values held by --set: from the YAML,
    then from `starts` random points (uniform in the middle 80 % of each bound, scaled as the
    fit is); fit.best is the best of all."""
    keys = {k: b for k, b in {**JOINT_FIT, **JOINT_EXTRA.get(config, {})}.items() if k not in _HELD}
    fit = JointFit(config, column, inflow, keys, trims, with_b)
    r0 = fit.residuals(fit.start())
    sol = fit.solve(max_nfev)
    lo, hi = fit.bounds()
    rng = np.random.default_rng(seed)
    for i in range(starts):
        x0 = lo + rng.uniform(0.1, 0.9, size=lo.size) * (hi - lo)
        end = fit.solve(max_nfev, x0=x0)
        print(f"  start {i + 1} of {starts}: ends at cost {2.0 * end.cost:.2f}, best so far"
              f" {fit.best[0]:.2f}")  # fmt: skip
    return fit, r0, sol


#: stage 2b (`paper`): the two unpublished airframe values that move Table 1's modes (and the
#: trims little): the fuselage crossflow drag of eq. 12 (yaw damping in the hover downwash; bounds
#: about Hoerner's crossflow drag of bodies, 0.6-1.2 (a circular cylinder), widened below) and
#: the fin area (directional stiffness and yaw damping in forward flight; Padfield's Puma fin is
#: 1.395 m^2 at lift slope 4; the upper bound adds the tail rotor's response to sideslip that
#: eq. 16 leaves out, 273 N s/m (`padfield`), as a fin: 2 k_v / (rho V a) = 2.7 m^2 at 80 kt)
#: and the fuselage reference line (FUSELAGE_LINE); and the hub height, the lever of the rotor
#: forces about the cg, which the paper does not print: Table 1 asks for about 0.7 of the roll
#: damping and dihedral our rotor gives at Padfield's 2.157 m (model_data.md, grade C;
#: `padfield` keeps it), and the lever is where they are made (HUB_LEVER)
TABLE1_FIT = {
    "fuselage_cd_pressure": (0.1, 1.2),
    "fin_area": (0.5, 4.0),
    **FUSELAGE_LINE,
    "hub_height": HUB_LEVER,
}
#: refitted with TABLE1_FIT in stage 2b, so that the trims hold: stage 2's values but the outer
#: bending spring, which stays stage 2's fit to the printed bending (freed here it moves to 2.5e5
#: with the same Table 1 count; Table 1 alone would stiffen it to its bound, 2e6, which halves
#: the direct cyclic hub forces of B_p, u/theta_c and v/theta_s, below 1e-2, that ours match)
TABLE1_TRIM_KEYS = tuple(k for k in FIT if k != "bend_spring_2")


def fit_table1(params, max_nfev: int):
    """Stage 2b: TABLE1_FIT with the trim values (TABLE1_TRIM_KEYS) fitted to Table 1 "our
    model" (frozen inflow), the eq. 25 trims and the appendix B_p entries above 1e-2 at once.

    A Cauchy loss (scipy least_squares, f_scale 1 = one tolerance) keeps an entry that no value
    reaches from deciding the fit."""
    keys = {**{k: FIT[k] for k in TABLE1_TRIM_KEYS}, **TABLE1_FIT}
    fit = JointFit("paper", "ours", "frozen", keys, trims=True, with_b=True)
    fit.trim_fit.base = params
    sol = fit.solve(max_nfev, loss="cauchy", f_scale=1.0)
    return fit.to_params(sol.x), sol


def matched_frozen(params) -> int:
    """Table 1 "our model" entries (hover and 80 kt) within tolerance with the inflow frozen."""
    from heli_plant_node.validation import mode_comparison

    res = mode_comparison(params, requirements=False)
    return sum(m["ok"] for d in res.values() for m in d["vs_ours_frozen_inflow"])


def scan_point(config: str, key: str, value: float) -> None:
    """One line of --scan: Table 1 counts with `key` = value (inflow eliminated)."""
    from heli_plant_node.validation import mode_comparison

    trim_mod._CACHE.clear()
    res = mode_comparison(_load(config).replace(**{key: value}), requirements=False)
    pad = [m for d in res.values() for m in d["vs_padfield"]]
    ours = [m for d in res.values() for m in d["vs_ours_frozen_inflow"]]
    print(
        f"{key} = {value:g}: closer to Padfield than the paper's model "
        f"{sum(m['closer_than_paper'] for m in pad)}/10, within tolerance of Padfield "
        f"{sum(m['ok'] for m in pad)}/10, of the paper's model (frozen inflow) "
        f"{sum(m['ok'] for m in ours)}/{len(ours)}",
        flush=True,
    )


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
    ap.add_argument(
        "--table1-only",
        action="store_true",
        help="only stage 2b (paper): crossflow drag, fin area and fuselage line, with the trim"
        " values, to eq. 25 and Table 1 (frozen inflow)",
    )
    ap.add_argument(
        "--joint",
        action="store_true",
        help="stage 4: every unpublished/C-D value to eq. 25 and Table 1 at once",
    )
    ap.add_argument("--inflow", choices=("frozen", "eliminated"), default=None)
    ap.add_argument(
        "--starts",
        type=int,
        default=0,
        help="stage 4: this many random starts as well (seed: --seed), best of all",
    )
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument(
        "--with-bp",
        action="store_true",
        help="stage 4: the appendix B_p entries above 1e-2 in the fit too (each over 10 %%)",
    )
    ap.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="hold a value other than the YAML's during the fit (written with --write)",
    )
    ap.add_argument(
        "--scan",
        metavar="KEY=V1,V2,...",
        help="print the Table 1 comparison (closer than the paper's model, within tolerance) "
        "for each value of one parameter",
    )
    args = ap.parse_args(argv)
    t0 = time.perf_counter()
    held = {}
    for a in args.set:
        key, _, value = a.partition("=")  # no "=": value "" fails below
        try:
            held[key] = float(value)
        except ValueError:
            ap.error(f"--set {a!r}: give KEY=NUMBER, e.g. --set hub_height=2.157")
    if held:
        _HELD.update(held)
    if args.scan:
        key, values = args.scan.split("=", 1)
        for v in values.split(","):
            scan_point(args.config, key, float(v))
        return 0
    if args.joint:
        column = "padfield" if args.config == "padfield" else "ours"
        inflow = args.inflow or ("eliminated" if column == "padfield" else "frozen")
        fit, r0, sol = fit_joint(
            args.config,
            column,
            inflow,
            column == "ours",
            args.max_nfev,
            args.with_bp,
            args.starts,
            args.seed,
        )
        cost, best = fit.best
        params = fit.to_params(best)
        r = fit.residuals(best)
        print(
            f"stage 4 ({column}, {inflow} inflow): {fit.calls} evaluations, "
            f"{time.perf_counter() - t0:.1f} s, cost {np.sum(r0**2):.2f} -> {cost:.2f}"
        )
        values = {k: getattr(params, k) for k in fit.keys}
        for k, v in values.items():
            print(f"  {k:26s} {getattr(fit.trim_fit.base, k):12.6g} -> {v:12.6g}")
        print("scaled residuals:", " ".join(f"{x:+.2f}" for x in r))
        if column == "ours":
            on_bound = [k for k, (lo, hi) in fit.keys.items() if min(abs(values[k] - lo),
                        abs(values[k] - hi)) <= 1e-6 * max(abs(lo), abs(hi), 1.0)]  # fmt: skip
            b_ok = sum(abs(e) <= 0.1 for e in b_frozen_errors(params))
            print(
                f"Table 1 'our model' (frozen inflow) within tolerance {matched_frozen(params)} of"
                f" 10; appendix B_p entries above 1e-2 within 10 %: {b_ok} of {N_B_ENTRIES};"
                f" on a bound: {', '.join(on_bound) or 'none'}"
            )
        if args.write:
            rms = float(np.sqrt(np.mean(r**2)))
            note = (
                f"tools/calibrate_model.py --joint, eq. 25 + Table 1 {column} "
                f"({inflow} inflow), rms {rms:.2f}"
            )
            write_yaml(args.config, values, note)
        return 0
    if args.table1_only:
        return run_table1(args, _load(args.config), t0)
    if args.modes_only:
        column = "padfield" if args.config == "padfield" else "ours"
        params, r0, sol = fit_modes(_load(args.config), column, args.max_nfev)
        print(f"stage 3: Table 1 '{column}' column, {time.perf_counter() - t0:.1f} s")
        print(f"cost: start {np.sum(r0**2):.2f} -> {np.sum(sol.fun**2):.2f}")
        values = {k: getattr(params, k) for k in {**MODE_FIT, **MODE_EXTRA.get(args.config, {})}}
        for k, v in values.items():
            print(f"  {k:24s} -> {v:.6g}")
        print("scaled residuals:", " ".join(f"{r:+.2f}" for r in sol.fun))
        if args.write:
            rms = float(np.sqrt(np.mean(sol.fun**2)))
            note = f"tools/calibrate_model.py --modes-only, Table 1 {column}, rms {rms:.2f}"
            write_yaml(args.config, values, note)
        return 0
    seg, seg_res = fit_blade(_load(args.config))
    print("stage 1: blade structure from appendix B_p (hover) and A_p rows (40 kt), frozen inflow:")
    for k, v in seg.items():
        print(f"  {k:24s} -> {v:.4f}")
    print("  scaled B / A errors:", " ".join(f"{r:+.3f}" for r in seg_res))
    if args.write:
        rms = float(np.sqrt(np.mean(seg_res**2)))
        write_yaml(
            args.config,
            seg,
            f"tools/calibrate_model.py stage 1, appendix B_p hover + A_p rows 40 kt, rms {rms:.3f}",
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
    if args.config == "paper":
        return run_table1(args, params, t0)
    return 0


def run_table1(args, params, t0: float) -> int:
    """Stage 2b with its report (and --write); params: the values fitted so far."""
    if args.config != "paper":
        print("stage 2b fits the paper's Table 1 column: --config paper only", file=sys.stderr)
        return 2
    before = matched_frozen(params)
    fitted, sol = fit_table1(params, args.max_nfev)
    after = matched_frozen(fitted)
    values = {k: getattr(fitted, k) for k in (*TABLE1_TRIM_KEYS, *TABLE1_FIT)}
    print(
        f"stage 2b: Table 1 'our model' (frozen inflow) within tolerance {before} -> {after} of "
        f"10, {time.perf_counter() - t0:.1f} s"
    )
    for k, v in values.items():
        print(f"  {k:24s} {getattr(params, k):12.6g} -> {v:12.6g}")
    print("scaled residuals:", " ".join(f"{r:+.2f}" for r in sol.fun))
    if args.write:
        note = (
            "tools/calibrate_model.py stage 2b, eq. 25 trims + Table 1 'our model' (frozen"
            f" inflow) + appendix B_p, Cauchy loss, {after} of 10 within tolerance"
        )
        write_yaml(args.config, values, note)
        print(f"written to {resolve_config_path(args.config)}")
    return 0



def run(argv: list[str] | None = None) -> int:
    """main() with a bad value or an untrimmable configuration reported in one line (exit 2)."""
    try:
        return main(argv)
    except (ConfigError, ModelError) as exc:
        print(f"calibrate_model: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(run())
