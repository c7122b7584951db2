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
    assert choose_disturbances(Ad, "input") == ("u_dot", "v_dot", "w_dot", "p_dot", "q_dot",
                                                 "r_dot")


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


def test_output_integrators_remove_offset(standin) -> None:
    """With an unmodelled constant input bias, output integrators remove the phi/theta offset."""
    assert _steady_error(standin, standin, "auto") < 5e-4
    assert _steady_error(standin, standin, "none") > 5e-3


def test_input_disturbances_reduce_offset(standin) -> None:
    """Six acceleration disturbances (n_d < n_y) cut the offset at least 10x (not to zero)."""
    assert _steady_error(standin, standin, "input") < 0.1 * _steady_error(standin, standin,
                                                                               "none")


def test_state_disturbance_prediction(standin) -> None:
    """The MPC's prediction with a state disturbance d equals simulating x+ = A x + B u + B_d d."""
    from heli_mpc_node.mpc import OUTPUT_STATE_INDEX, CondensedMPC

    Ad, Bd, _ = discretize(standin)
    est = KalmanEstimator(Ad, Bd, EstimatorSettings(disturbance="input"))
    mpc = CondensedMPC(standin, MPCSettings(Hp=8), est.output_disturbance_map([6, 7, 8, 3, 4, 5]),
                       (Ad, Bd), est.state_disturbance_map())
    rng = np.random.default_rng(3)
    xe = rng.standard_normal(41 + 6) * 1e-3
    u = rng.standard_normal(4) * 1e-3
    x, ys = xe[:41].copy(), []
    for _ in range(8):
        x = Ad @ x + Bd @ u + est.Bdist @ xe[41:]
        ys.append(x[list(OUTPUT_STATE_INDEX)])
    np.testing.assert_allclose(mpc.free_response(xe, u), np.concatenate(ys), rtol=1e-10,
                               atol=1e-15)
