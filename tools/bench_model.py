"""Benchmark of the model core (prints figures; not a test).

One periodic evaluation (numpy reference and numba-compiled, fast.py), one averaged
(constant-coefficient) evaluation, one trim (hover and 80 kt from scratch) and one linearisation
(with the step-halving check), each on both back-ends (model.averaged_batch backend "numpy" and
"auto" = numba), the real-time factor of NonlinearPlant at its default substeps on
both back-ends, and the numba first-call times: cold (compiling into an empty cache, in a
subprocess) and warm (loading the cache=True machine code).
Run: python tools/bench_model.py [--config paper] [--no-compile-time] [--json]
"""

from __future__ import annotations

import argparse
import functools
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np
from heli_plant_node.linearize import linearize
from heli_plant_node.params import load_helicopter
from heli_plant_node.simulate import NonlinearPlant

from heli_plant_node import fast, model, trim

_FIRST_CALL = """
import time
t0 = time.perf_counter()
import numpy as np
from heli_plant_node import fast, trim
from heli_plant_node.params import load_helicopter
from heli_plant_node.simulate import NonlinearPlant
p = load_helicopter({config!r})
r = trim.trim(p, "hover")
t1 = time.perf_counter()
NonlinearPlant(p, r, backend="numba").step(r.u_trim)
fast.periodic_derivatives(p, r.x_trim, r.u_trim, 0.0, 10.0)
print(time.perf_counter() - t1)
"""


def _best(fn, repeat: int) -> float:
    best = np.inf
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t)
    return best


def _first_call_s(config: str, cache_dir: str | None) -> float:
    env = dict(os.environ)
    if cache_dir is not None:
        env["NUMBA_CACHE_DIR"] = cache_dir
    out = subprocess.run(
        [sys.executable, "-c", _FIRST_CALL.format(config=config)],
        env=env,
        capture_output=True,
        text=True,
        check=True,
    )
    return float(out.stdout.split()[-1])


def _sim(p, r, backend: str, ticks: int) -> tuple[float, float]:
    plant = NonlinearPlant(p, r, backend=backend)
    plant.step(r.u_trim)  # compiled / cached before timing
    t = time.perf_counter()
    for _ in range(ticks):
        plant.step(r.u_trim)
    wall = time.perf_counter() - t
    return ticks * plant.dt / wall, plant.evaluations / (ticks + 1)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", default="paper")
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--no-compile-time", action="store_true", help="skip the subprocess timings")
    args = ap.parse_args(argv)
    p = load_helicopter(args.config)
    out: dict[str, float | str] = {}
    r = trim.trim(p, "hover")
    x, u = r.x_trim, r.u_trim
    out["eval_periodic_numpy_ms"] = 1e3 * _best(lambda: model.derivatives(p, x, u, 0.3), 200)
    if fast.AVAILABLE:
        lam = r.inflow["lambda0"]
        fast.periodic_derivatives(p, x, u, 0.3, lam)
        out["eval_periodic_numba_ms"] = 1e3 * _best(
            lambda: fast.periodic_derivatives(p, x, u, 0.3, lam), 2000
        )
        out["eval_periodic_ratio"] = out["eval_periodic_numpy_ms"] / out["eval_periodic_numba_ms"]
    out["eval_averaged_numpy_ms"] = 1e3 * _best(lambda: model.averaged_derivatives(p, x, u), 50)
    if fast.AVAILABLE:
        xb, ub = x[None], u[None]
        fast.averaged_batch(p, xb, ub)
        out["eval_averaged_numba_ms"] = 1e3 * _best(lambda: fast.averaged_batch(p, xb, ub), 500)

    def fresh_trim(cond):
        trim._CACHE.clear()
        trim._POINTS.clear()
        return trim.trim(p, cond)

    r80 = trim.trim(p, "level:80kt")
    batch = model.averaged_batch
    for backend in ("numpy", "auto") if fast.AVAILABLE else ("numpy",):
        # trim and linearize reach the averaged model through model.averaged_batch
        model.averaged_batch = functools.partial(batch, backend=backend)
        tag = "numpy" if backend == "numpy" else "numba"
        out[f"trim_hover_{tag}_s"] = _best(lambda: fresh_trim("hover"), 3)
        out[f"trim_80kt_from_scratch_{tag}_s"] = _best(lambda: fresh_trim("level:80kt"), 2)
        out[f"linearize_{tag}_s"] = _best(lambda: linearize(p, r80), 2)
        out[f"linearize_no_check_{tag}_s"] = _best(lambda: linearize(p, r80, check=False), 2)
    model.averaged_batch = batch
    if fast.AVAILABLE:
        out["trim_80kt_plus_linearize_ratio"] = (
            out["trim_80kt_from_scratch_numpy_s"] + out["linearize_numpy_s"]
        ) / (out["trim_80kt_from_scratch_numba_s"] + out["linearize_numba_s"])
    out["sim_substeps"] = NonlinearPlant(p, r).substeps
    for cond, res in (("hover", r), ("80kt", r80)):
        rt_np, evals = _sim(p, res, "numpy", 27)
        out[f"sim_{cond}_real_time_factor_numpy"] = rt_np
        if fast.AVAILABLE:
            rt_nb, _ = _sim(p, res, "numba", 270)
            out[f"sim_{cond}_real_time_factor_numba"] = rt_nb
            out[f"sim_{cond}_ratio"] = rt_nb / rt_np
    out["sim_evals_per_tick"] = evals
    if fast.AVAILABLE and not args.no_compile_time:
        with tempfile.TemporaryDirectory() as cold:
            out["numba_first_call_cold_compile_s"] = _first_call_s(args.config, cold)
        _first_call_s(args.config, None)  # make sure the default cache is populated
        out["numba_first_call_cached_s"] = _first_call_s(args.config, None)
    if args.json:
        print(json.dumps(out, indent=1))
    else:
        for k, v in out.items():
            print(f"{k:40s} {v:10.4g}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
