"""The in-process closed-loop study: plant + noise, estimator, MPC and reference, by seed.

The factories here are the ones the ROS nodes call (plant node: build_harness, MPC node:
build_controller, reference node: build_reference), so a lockstep ROS run reproduces the study.
Per tick k (brief, "Times"; the harness draws noise in this fixed order):

    z = harness.measure(); r = reference.at(t_k); u, info = controller.step(z, r)
    harness.advance(u)

Plants:
* linear (the paper's setting): the physics model linearised about the scenario's trim, ZOH.
  For the plant change of examples 3 and 5 (mass and every inertia times mass_scale) the plant
  is the linearisation of the scaled helicopter, written as perturbations about the nominal
  trim (the paper simulates perturbation models: the controller's input perturbation drives the
  scaled model's perturbation dynamics).
* nonlinear (beyond the paper): heli_plant_node.simulate.NonlinearPlant of the (scaled)
  helicopter, started at its own trim; the controller keeps the nominal linear model.
"""

from __future__ import annotations

import dataclasses
import re
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Any

import numpy as np
from heli_plant_node.plant import LinearPlant, NoiseSettings, PlantHarness
from heli_reference_node.reference import PiecewiseConstantReference

from .controller import Controller, StepInfo
from .scenario import Scenario
from .settings import ConfigError


class StudyError(RuntimeError):
    """The study cannot run (e.g. the physics model is missing); the message says why."""


@lru_cache(maxsize=16)
def _linear_model_cached(config: str, condition: str, mass_scale: float) -> Any:
    try:
        from heli_plant_node.linearize import linear_model
    except ImportError as exc:
        raise StudyError(
            f"the physics model's linearisation (heli_plant_node.linearize) is not available: "
            f"{exc}"
        ) from None
    return linear_model(config=config, condition=condition, mass_scale=mass_scale)


def controller_model(scenario: Scenario) -> Any:
    """The controller's internal model: the nominal helicopter linearised at the trim."""
    return _linear_model_cached(scenario.helicopter, scenario.condition, 1.0)


def heading_rate(scenario: Scenario) -> float:
    """Trim heading rate (rad/s) of a turn condition "turn:<V>kt,<rate>rad/s,<gamma>rad", else 0."""
    m = re.match(r"\s*turn\s*:[^,]*,\s*([-+0-9.eE]+)\s*rad/s", scenario.condition)
    return float(m.group(1)) if m else 0.0


def _euler_rate_trim(scenario: Scenario) -> np.ndarray:
    # The linear plant (a perturbation model) has no heading ramp; the nonlinear one turns.
    rate = heading_rate(scenario) if scenario.plant == "nonlinear" else 0.0
    return np.array([0.0, 0.0, rate])


def build_harness(scenario: Scenario, plant_model: Any = None) -> PlantHarness:
    """The scenario's plant with its seeded noise (plant_model overrides the linear plant)."""
    noise = NoiseSettings(np.asarray(scenario.process_std), np.asarray(scenario.measurement_std))
    if plant_model is not None:
        return PlantHarness(LinearPlant(plant_model), noise, scenario.seed)
    if scenario.plant == "linear":
        nominal = controller_model(scenario)
        if scenario.mass_scale == 1.0:
            model = nominal
        else:
            scaled = _linear_model_cached(scenario.helicopter, scenario.condition,
                                          float(scenario.mass_scale))
            model = dataclasses.replace(scaled, x_trim=nominal.x_trim, u_trim=nominal.u_trim,
                                        condition=f"{scaled.condition} (mass x"
                                                  f"{scenario.mass_scale}, nominal trim)")
        return PlantHarness(LinearPlant(model), noise, scenario.seed)
    try:
        from heli_plant_node.params import load_helicopter
        from heli_plant_node.simulate import NonlinearPlant
        from heli_plant_node.trim import FlightCondition, trim
    except ImportError as exc:
        raise StudyError(f"the nonlinear plant (heli_plant_node.simulate) is missing: {exc}") \
            from None
    params = load_helicopter(scenario.helicopter)
    if scenario.mass_scale != 1.0:
        params = params.scaled(scenario.mass_scale)
    tr = trim(params, FlightCondition.parse(scenario.condition))
    return PlantHarness(NonlinearPlant(params, tr), noise, scenario.seed)


def build_controller(scenario: Scenario, model: Any = None) -> Controller:
    """The scenario's controller on the nominal model (or ``model`` if given)."""
    m = controller_model(scenario) if model is None else model
    return Controller(m, scenario.mpc, scenario.estimator, _euler_rate_trim(scenario))


def build_reference(scenario: Scenario) -> PiecewiseConstantReference:
    """The scenario's piecewise-constant reference, clipped to its Euler-angle limits."""
    return PiecewiseConstantReference(scenario.reference_steps, scenario.mpc.euler_min,
                                      scenario.mpc.euler_max)


@dataclass
class StudyResult:
    """One closed-loop run.  Arrays are per tick k = 0..N-1 at t_k = k dt: true state x_k (41,
    absolute SI, the one measured at tick k), measurement z_k, command u_k (absolute), reference
    r_k (variations from trim); infos: the controller's StepInfo per tick.  x_trim, u_trim and
    euler_trim (N, 3) are the controller's trim, used for the variations from trim."""

    scenario: Scenario
    t: np.ndarray
    state: np.ndarray
    measurement: np.ndarray
    command: np.ndarray
    reference: np.ndarray
    infos: list[StepInfo]
    x_trim: np.ndarray
    u_trim: np.ndarray
    euler_trim: np.ndarray
    metrics: dict = field(default_factory=dict)

    def data(self) -> dict[str, np.ndarray]:
        """The arrays plots.plot_run and metrics.compute_metrics take."""
        return {"t": self.t, "state": self.state, "measurement": self.measurement,
                "command": self.command, "reference": self.reference, "x_trim": self.x_trim,
                "u_trim": self.u_trim, "euler_trim": self.euler_trim,
                "solve_time_s": np.array([i.solve_time_s for i in self.infos]),
                "step_time_s": np.array([i.step_time_s for i in self.infos]),
                "iterations": np.array([i.iterations for i in self.infos]),
                "held": np.array([i.held for i in self.infos]),
                "slack": np.array([i.slack for i in self.infos])}


def run_study(scenario: Scenario, model: Any = None, plant_model: Any = None,
              progress: Any = None) -> StudyResult:
    """Run the scenario's closed loop for round(duration/dt) ticks and compute its metrics.

    model / plant_model: override the controller's model / the linear plant's model (tests).
    progress: optional callable(k, N) called after each tick.  If the plant raises (a diverged
    nonlinear simulation), the run stops there: the arrays end at that tick and
    ``metrics["plant_failure"]`` says when and why (otherwise it is None).
    """
    from .metrics import compute_metrics

    harness = build_harness(scenario, plant_model)
    controller = build_controller(scenario, model)
    reference = build_reference(scenario)
    if abs(harness.dt - controller.dt) > 1e-12:
        raise ConfigError(f"plant tick {harness.dt} s differs from the controller's "
                          f"{controller.dt} s")
    n = scenario.n_ticks
    dt = harness.dt
    t = np.arange(n) * dt
    X = np.zeros((n, harness.plant.state.shape[0]))
    Z = np.zeros((n, 9))
    U = np.zeros((n, 4))
    Rf = np.zeros((n, 3))
    E = np.zeros((n, 3))
    infos: list[StepInfo] = []
    failure: dict | None = None
    for k in range(n):
        X[k] = harness.plant.state
        z = harness.measure()
        r = reference.at(t[k])
        u, info = controller.step(z, r)
        Z[k], U[k], Rf[k] = z, u, r
        E[k] = controller.trim_measurement(k)[6:9]
        infos.append(info)
        try:
            harness.advance(u)
        except Exception as exc:  # the plant failed (e.g. the nonlinear model diverged)
            failure = {"tick": k, "t_s": float(t[k]), "error": f"{type(exc).__name__}: {exc}"}
            break
        if progress is not None:
            progress(k + 1, n)
    m = len(infos)
    result = StudyResult(scenario, t[:m], X[:m], Z[:m], U[:m], Rf[:m], infos,
                         controller.x_trim.copy(), controller.u_trim.copy(), E[:m])
    result.metrics = compute_metrics(result.data(), scenario, reference.step_times())
    result.metrics["plant_failure"] = failure
    if failure is not None and progress is not None:
        progress(n, n)
    return result
