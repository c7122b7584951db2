"""Bad input gets a clear error naming the field (issue 4, "Must show")."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from heli_mpc_node.controller import Controller
from heli_mpc_node.mpc import ModelShapeError
from heli_mpc_node.settings import ConfigError, EstimatorSettings, MPCSettings
from heli_plant_node.linear_model import LinearModel


def test_defaults_are_example1() -> None:
    s = MPCSettings()
    assert (s.Hp, s.Hu) == (20, 2)
    assert s.euler_min == (-1.0, -0.01, -0.01) and s.euler_max == (0.0, 0.01, 0.01)
    assert s.input_min == (0.0, -0.18, -0.18, 0.0) and s.input_max == (0.35, 0.18, 0.18, 1.0)
    assert s.increment_max == (0.175, 0.09, 0.09, 0.5)
    assert s.soft_outputs is True


def test_hu_larger_than_hp() -> None:
    with pytest.raises(ConfigError, match=r"Hu = 21 is larger than MPCSettings.Hp = 20"):
        MPCSettings(Hu=21)


@pytest.mark.parametrize("field,value", [("Q", [1.0, 0.0, 1.0]), ("R", -1.0), ("Q", 0)])
def test_non_positive_weights(field: str, value) -> None:
    with pytest.raises(ConfigError, match=rf"MPCSettings\.{field}: weights must be positive"):
        MPCSettings(**{field: value})


def test_lower_limit_above_upper() -> None:
    with pytest.raises(ConfigError, match=r"euler_min\[theta\] = 0.02 is above .*euler_max"):
        MPCSettings(euler_min=(-1, 0.02, -0.01))
    with pytest.raises(ConfigError, match=r"input_min\[theta_s\] = 0.2 is above"):
        MPCSettings(input_min=(0, -0.18, 0.2, 0))
    with pytest.raises(ConfigError, match=r"increment_max\[theta_T\]"):
        MPCSettings(increment_max=(0.1, 0.1, 0.1, 0.0))


def test_wrong_shapes_and_values() -> None:
    with pytest.raises(ConfigError, match=r"MPCSettings\.R: expected a number or 4 numbers"):
        MPCSettings(R=(1.0, 1.0))
    with pytest.raises(ConfigError, match=r"MPCSettings\.backend: unknown back-end 'cplex'"):
        MPCSettings(backend="cplex")
    with pytest.raises(ConfigError, match=r"MPCSettings\.Hp: must be a positive integer"):
        MPCSettings(Hp=0)
    with pytest.raises(ConfigError, match=r"EstimatorSettings\.measurement_std"):
        EstimatorSettings(measurement_std=0.0)
    with pytest.raises(ConfigError, match=r"EstimatorSettings\.disturbance: unknown model"):
        EstimatorSettings(disturbance="all")


def test_model_of_wrong_shape(standin) -> None:
    small = LinearModel(-np.eye(10), np.ones((10, 4)), np.zeros(10), np.zeros(4), 27.0, 7.5,
                        state_names=tuple(f"x{i}" for i in range(10)))
    with pytest.raises(ModelShapeError, match=r"model\.A: shape \(10, 10\), expected \(41, 41\)"):
        Controller(small)
    bad = dataclasses.replace(standin)
    object.__setattr__(bad, "B", np.ones((41, 3)))
    with pytest.raises(ModelShapeError, match=r"model\.B: shape \(41, 3\), expected \(41, 4\)"):
        Controller(bad)


def test_reconfigure_is_validated_and_applied_next_step(standin) -> None:
    c = Controller(standin)
    with pytest.raises(ConfigError, match=r"unknown parameter\(s\) \['Hpp'\]"):
        c.reconfigure(Hpp=3)
    with pytest.raises(ConfigError, match=r"Hu = 30 is larger"):
        c.reconfigure(Hu=30)
    z = standin.x_trim[:9].copy()
    r = np.array([-0.5, 0.0, 0.0])
    u0, _ = c.step(z, r)
    # a much tighter increment limit on theta_c takes effect at the next step, not before
    c.reconfigure(increment_max=(0.175, 0.001, 0.09, 0.5), Q=[2.0, 1.0, 1.0])
    assert c.settings.increment_max[1] == 0.09
    u1, _ = c.step(z, r)
    assert c.settings.increment_max[1] == 0.001 and c.settings.Q == (2.0, 1.0, 1.0)
    assert abs(u1[1] - u0[1]) <= 0.001 + 1e-12
    c.reconfigure(disturbance="none")
    c.step(z, r)
    assert c.estimator.disturbances == ()


def test_reconfigure_keeps_the_estimate(standin) -> None:
    """Re-applying unchanged settings rebuilds the QP but leaves the trajectory as it was."""
    rng = np.random.default_rng(5)
    a, b = Controller(standin), Controller(standin)
    for k in range(40):
        z = standin.x_trim[:9] + rng.standard_normal(9) * 1e-3
        r = np.array([-0.2 if k > 5 else 0.0, 0.0, 0.0])
        if k == 20:
            b.reconfigure(Q=(1.0, 1.0, 1.0), disturbance="input")
        ua, _ = a.step(z, r)
        ub, _ = b.step(z, r)
        np.testing.assert_allclose(ub, ua, atol=1e-12)


def test_time_varying_filter_controller_matches_steady(standin) -> None:
    """The time-varying filter path gives the steady-filter commands once P has converged
    (to 1e-3 rad: the early, different gains leave a slowly decaying estimate difference)."""
    from heli_mpc_node.settings import EstimatorSettings

    a = Controller(standin, estimator=EstimatorSettings(disturbance="none"))
    b = Controller(standin, estimator=EstimatorSettings(disturbance="none", kind="time_varying"))
    rng = np.random.default_rng(6)
    for k in range(400):
        z = standin.x_trim[:9] + rng.standard_normal(9) * 1e-4
        r = np.array([-0.1 if k > 300 else 0.0, 0.0, 0.0])
        ua, _ = a.step(z, r)
        ub, info = b.step(z, r)
    assert not info.held
    np.testing.assert_allclose(ub, ua, atol=1e-3)
