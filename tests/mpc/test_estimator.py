"""Kalman filter with output-disturbance integrators (paper: M_p = [I9, 0])."""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla
from heli_mpc_node.controller import Controller
from heli_mpc_node.estimator import KalmanEstimator, choose_disturbances
from heli_mpc_node.mpc import discretize
from heli_mpc_node.settings import EstimatorSettings, MPCSettings
from heli_plant_node.plant import LinearPlant, NoiseSettings, PlantHarness


def test_heading_integrator_gets_no_disturbance(standin) -> None:
    Ad, _, _ = discretize(standin)
    chosen = choose_disturbances(Ad, "auto")
    assert "psi" not in chosen and len(chosen) == 8
    assert choose_disturbances(Ad, "euler") == ("phi", "theta")
    assert choose_disturbances(Ad, "none") == ()


def test_estimate_converges_to_true_state(standin) -> None:
    """Noise-free plant from an unknown initial state: the estimate converges to it."""
    Ad, Bd, _ = discretize(standin)
    est = KalmanEstimator(Ad, Bd, EstimatorSettings(disturbance="none"))
    plant = LinearPlant(standin)
    x0 = np.zeros(41)
    x0[3:9] = [0.01, -0.02, 0.01, 0.05, -0.03, 0.02]
    plant.reset(x0)
    rng = np.random.default_rng(0)
    err0 = None
    for _ in range(300):
        est.correct(plant.state[:9] - standin.x_trim[:9])
        err = np.abs(est.x[:9] - plant.deviation[:9]).max()
        err0 = err if err0 is None else err0
        du = rng.standard_normal(4) * 1e-3
        est.predict(du)
        plant.step(standin.u_trim + du)
    assert err < 1e-6 < err0


def test_time_varying_gain_tends_to_steady(standin) -> None:
    """The propagated covariance converges to the DARE solution and stays there."""
    Ad, Bd, _ = discretize(standin)
    est = KalmanEstimator(Ad, Bd, EstimatorSettings(kind="time_varying", disturbance="none"))
    steady = KalmanEstimator(Ad, Bd, EstimatorSettings(disturbance="none"))
    P = sla.solve_discrete_are(steady.A.T, steady.C.T, steady.Qn, steady.Rn)
    for _ in range(3000):
        est.correct(np.zeros(9))
        est.predict(np.zeros(4))
    np.testing.assert_allclose(est.P, P, rtol=1e-6, atol=1e-9 * np.abs(P).max())


def _steady_error(model, plant_model, disturbance: str) -> float:
    c = Controller(model, MPCSettings(euler_min=(-1, -1, -1), euler_max=(1, 1, 1)),
                   EstimatorSettings(disturbance=disturbance, disturbance_std=1e-3))
    h = PlantHarness(LinearPlant(plant_model), NoiseSettings.none(), seed=0)
    r = np.array([0.0, 0.0, 0.0])
    # a constant input disturbance on the plant the controller does not know about
    bias = np.array([0.0, 0.004, 0.0, 0.0])
    for _ in range(6000):  # the stand-in has a slow (~40 s) speed mode
        u, _ = c.step(h.measure(), r)
        h.advance(u + bias)
    return float(np.abs(h.plant.deviation[6:8]).max())


def test_output_disturbance_integrators_remove_offset(standin) -> None:
    """With an unmodelled constant input bias, integrators remove the phi/theta offset."""
    with_int = _steady_error(standin, standin, "auto")
    without = _steady_error(standin, standin, "none")
    assert with_int < 5e-4
    assert without > 5e-3
