"""Shared contracts: state order, nondimensional scaling, exact ZOH, the seeded noisy harness."""

from __future__ import annotations

import numpy as np
import pytest
from heli_plant_node.discretize import zoh
from heli_plant_node.linear_model import LinearModel
from heli_plant_node.paper_data import appendix_b, validation_targets
from heli_plant_node.plant import LinearPlant, NoiseSettings, PlantHarness
from heli_plant_node.states import STATE_NAMES, index, nondimensional_scale
from scipy.integrate import solve_ivp


def test_state_order_matches_eq38() -> None:
    targets = validation_targets()
    paper = [n.removesuffix("_A") for n in targets["state_order"]]
    assert list(STATE_NAMES) == paper
    assert index("beta_c_dot") == 12


def test_nondimensional_gravity_entry() -> None:
    # A_SI[u, theta] = -g maps to -g / (Omega^2 R) = -1.79e-3 in the paper's hover A_p.
    A = np.zeros((41, 41))
    A[index("u"), index("theta")] = -9.81
    m = LinearModel(A, np.zeros((41, 4)), np.zeros(41), np.zeros(4), 27.0, 7.5)
    A_nd, _ = m.nondimensional()
    assert A_nd[index("u"), index("theta")] == pytest.approx(-1.79e-3, rel=3e-3)
    back = LinearModel.from_nondimensional(A_nd, np.zeros((41, 4)), m.x_trim, m.u_trim, 27.0, 7.5)
    np.testing.assert_allclose(back.A, A, atol=1e-15)
    assert nondimensional_scale(27.0, 7.5)[index("p")] == pytest.approx(1 / 27)


def test_zoh_matches_integration() -> None:
    rng = np.random.default_rng(0)
    A = rng.standard_normal((5, 5)) - 2 * np.eye(5)
    B = rng.standard_normal((5, 2))
    x0, u = rng.standard_normal(5), rng.standard_normal(2)
    Ad, Bd = zoh(A, B, 0.1)
    sol = solve_ivp(lambda t, x: A @ x + B @ u, (0, 0.1), x0, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(Ad @ x0 + Bd @ u, sol.y[:, -1], atol=1e-9)
    with pytest.raises(ValueError, match="sample time"):
        zoh(A, B, 0.0)


def test_harness_is_deterministic_by_seed() -> None:
    rng = np.random.default_rng(1)
    A = -np.eye(41) + 0.01 * rng.standard_normal((41, 41))
    model = LinearModel(A, rng.standard_normal((41, 4)), np.zeros(41), np.full(4, 0.1), 27.0, 7.5)
    runs = []
    for _ in range(2):
        h = PlantHarness(LinearPlant(model), NoiseSettings(1e-3, 1e-2), seed=7)
        zs = []
        for k in range(20):
            zs.append(h.measure())
            h.advance(model.u_trim + 0.01 * np.sin(k))
        runs.append(np.array(zs))
    np.testing.assert_array_equal(runs[0], runs[1])
    assert np.std(runs[0][:, 0]) > 0
    with pytest.raises(ValueError, match="measurement_std"):
        NoiseSettings(0.0, -1.0)


def test_appendix_b_rows_land_on_rate_states() -> None:
    B = appendix_b("hover_1kt")
    assert B.shape == (41, 4)
    # Controls enter the rotor equations on the rate rows only (second-order blade equations).
    assert np.all(B[9::2] == 0.0)
    assert B[index("beta_0_dot"), 0] == pytest.approx(0.391)
    assert B[index("beta3_s_dot"), 2] == pytest.approx(2.56)
