"""Benchmark of the model core (prints figures; not a test).

One periodic evaluation, one averaged (constant-coefficient) evaluation, one trim (hover and
80 kt from scratch), one linearisation (with the step-halving check), and the real-time factor of
NonlinearPlant at its default substeps.  Run: python tools/bench_model.py [--config paper]
"""

from __future__ import annotations

import argparse
import json
import sys
import time

import numpy as np
from heli_plant_node.linearize import linearize
from heli_plant_node.params import load_helicopter
from heli_plant_node.simulate import NonlinearPlant

from heli_plant_node import model, trim


def _best(fn, repeat: int) -> float:
    best = np.inf
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t)
    return best


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", default="paper")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)
    p = load_helicopter(args.config)
    out = {}
    r = trim.trim(p, "hover")
    x, u = r.x_trim, r.u_trim
    out["eval_periodic_ms"] = 1e3 * _best(lambda: model.derivatives(p, x, u, 0.3), 200)
    out["eval_averaged_ms"] = 1e3 * _best(lambda: model.averaged_derivatives(p, x, u), 50)

    def fresh_trim(cond):
        trim._CACHE.clear()
        trim._POINTS.clear()
        return trim.trim(p, cond)

    out["trim_hover_s"] = _best(lambda: fresh_trim("hover"), 3)
    out["trim_80kt_from_scratch_s"] = _best(lambda: fresh_trim("level:80kt"), 2)
    r80 = trim.trim(p, "level:80kt")
    out["linearize_s"] = _best(lambda: linearize(p, r80), 2)
    out["linearize_no_check_s"] = _best(lambda: linearize(p, r80, check=False), 2)
    plant = NonlinearPlant(p, r)
    ticks = 54
    t = time.perf_counter()
    for _ in range(ticks):
        plant.step(u)
    wall = time.perf_counter() - t
    out["sim_substeps"] = plant.substeps
    out["sim_real_time_factor"] = ticks * plant.dt / wall
    out["sim_evals_per_tick"] = plant.evaluations / ticks
    if args.json:
        print(json.dumps(out, indent=1))
    else:
        for k, v in out.items():
            print(f"{k:28s} {v:10.4g}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
