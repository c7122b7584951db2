"""Nonlinear plant: RK4 convergence, agreement with the linear model, mass change."""

from __future__ import annotations

import numpy as np
import pytest
from heli_plant_node.linearize import linearize
from heli_plant_node.params import load_helicopter
from heli_plant_node.plant import LinearPlant
from heli_plant_node.simulate import NonlinearPlant

from heli_plant_node import trim


@pytest.fixture(scope="module")
def setup():
    p = load_helicopter("paper")
    return p, trim.trim(p, "hover")


def _run(p, res, substeps, ticks, du):
    plant = NonlinearPlant(p, res, substeps=substeps)
    for _ in range(ticks):
        plant.step(res.u_trim + du)
    return plant.deviation


def test_rk4_converges_at_fourth_order(setup):
    p, res = setup
    du = np.array([0.02, 0.01, -0.01, 0.02])
    ref = _run(p, res, 128, 1, du)
    e8, e16 = (np.abs(_run(p, res, n, 1, du) - ref).max() for n in (8, 16))
    # 4th order once h is in the asymptotic range (ratio ~16 per halving); at the default
    # 6 substeps (|lambda h| ~ 1.1 on the fastest bending mode) the error after one tick is
    # under 1 % of the response (0.4 %; 2.2 % with 4 substeps, which is why 6 is the default)
    assert e16 < e8 / 10
    assert NonlinearPlant(p, res).substeps == 6
    e6 = np.abs(_run(p, res, 6, 1, du) - ref).max()
    assert e6 < 1e-2 * np.abs(ref).max()


def test_nonlinear_plant_follows_the_linear_model_for_small_inputs(setup):
    p, res = setup
    lm = linearize(p, res)
    du = np.array([0.002, 0.0, 0.0, 0.0])
    nl = NonlinearPlant(p, res)
    lin = LinearPlant(lm)
    for _ in range(10):
        nl.step(res.u_trim + du)
        lin.step(res.u_trim + du)
    dn, dl = nl.deviation, lin.deviation
    # heave velocity after 10 ticks (0.37 s): same response within 10 %
    assert dn[2] == pytest.approx(dl[2], rel=0.1)
    assert abs(dl[2]) > 1e-3


def test_plant_protocol_and_reset(setup):
    p, res = setup
    plant = NonlinearPlant(p, res)
    assert plant.dt == pytest.approx(1 / 27)
    plant.step(res.u_trim)
    plant.perturb(np.r_[1.0, np.zeros(40)])
    assert plant.deviation[0] == pytest.approx(1.0, abs=0.01)
    plant.reset()
    np.testing.assert_array_equal(plant.state, res.x_trim)


def test_lighter_plant_uses_its_own_trim(setup):
    p, res = setup
    light = p.scaled(0.9)
    r9 = trim.trim(light, "hover")
    plant = NonlinearPlant(light, r9)
    assert not np.allclose(r9.x_trim, res.x_trim)
    # at its own trim, the lighter plant stays close to equilibrium over 5 ticks
    for _ in range(5):
        plant.step(r9.u_trim)
    assert np.abs(plant.deviation[0:6]).max() < 0.05


def test_averaged_trim_is_near_equilibrium_of_the_periodic_model_at_40kt():
    """Gaonkar-Peters: the constant-coefficient trim holds the periodic plant close at 40 kt.

    Over 1 s at the trim input the 4/rev forcing of the periodic model moves the fuselage states
    by about 0.02 m/s and 0.002 rad/s (measured), and a small lateral-cyclic step gives the
    response of the linear model within 25 %.
    """
    p = load_helicopter("paper")
    r = trim.trim(p, "level:40kt")
    plant = NonlinearPlant(p, r)
    for _ in range(27):
        plant.step(r.u_trim)
    d = plant.deviation
    assert np.abs(d[0:3]).max() < 0.05 and np.abs(d[3:6]).max() < 0.005
    plant.reset()
    lin = LinearPlant(linearize(p, r))
    du = np.array([0.0, 0.005, 0.0, 0.0])
    for _ in range(10):
        plant.step(r.u_trim + du)
        lin.step(r.u_trim + du)
    assert plant.deviation[3] == pytest.approx(lin.deviation[3], rel=0.25)  # roll rate
    assert plant.deviation[6] == pytest.approx(lin.deviation[6], rel=0.25)  # roll angle
