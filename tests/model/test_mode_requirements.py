"""Quasi-static derivatives, mode residuals and the inverse derivative problem."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from heli_plant_node.linearize import linearize
from heli_plant_node.mode_matching import (
    ModeMatch,
    flight_eigenvalues,
    flight_modes_with_character,
    match_modes,
    mode_residuals,
)
from heli_plant_node.mode_requirements import kinematic_part, quasi_static, required_derivatives
from heli_plant_node.trim import trim


@pytest.fixture(scope="module")
def frozen(params):
    return {
        key: linearize(params, trim(params, cond), inflow="frozen")
        for key, cond in (("hover", "hover"), ("80", "level:80kt"))
    }


def test_participation_separates_decoupled_axes_whatever_the_state_units():
    """A 41-state A with a longitudinal block (u, q, theta), a lateral block (v, p, phi) and
    heave and yaw on their own gives shares of exactly 1 and 0, and rescaling the states (SI to
    any units) leaves the character unchanged: participation factors are scale invariant."""
    A = -50.0 * np.eye(41)  # rotor states: fast and far from the flight modes
    A[8, 8] = -0.5  # heading: kept as a mode here (not an integrator)
    lon = {(0, 0): -0.02, (0, 7): -9.81, (4, 0): 0.01, (4, 4): -0.6, (7, 4): 1.0, (7, 7): 0.0}
    lat = {(1, 1): -0.05, (1, 6): 9.81, (3, 1): -0.03, (3, 3): -1.4, (6, 3): 1.0, (6, 6): 0.0}
    for blk in (lon, lat):
        for (i, j), a in blk.items():
            A[i, j] = a
    A[2, 2], A[5, 5] = -1.1, -0.3
    lam, chars = flight_modes_with_character(A, 27.0, 7.5)
    by = {round(z.real, 3): c for z, c in zip(lam, chars)}
    assert by[-1.1].longitudinal == pytest.approx(1.0) and by[-1.1].main_states[0] == "w"
    assert by[-0.3].longitudinal == pytest.approx(0.0) and by[-0.3].main_states[0] == "r"
    kinds = sorted(c.kind for c in chars)
    assert kinds.count("longitudinal") >= 2 and kinds.count("lateral") >= 3
    S = np.diag(np.geomspace(1e-3, 1e3, 41))
    lam2, chars2 = flight_modes_with_character(S @ A @ np.linalg.inv(S), 27.0, 7.5)
    for z, c in zip(lam2, chars2):
        k = int(np.argmin(np.abs(lam - z)))
        assert c.longitudinal == pytest.approx(chars[k].longitudinal, abs=1e-9)
        assert c.main_states == chars[k].main_states


def test_the_paper_models_flight_modes_are_what_table1_names(frozen):
    """Our modes (inflow frozen) by participation: at 80 kt the Dutch roll is lateral (v, r), the
    phugoid longitudinal (u, theta), the spiral lateral (phi), the roll subsidence lateral (p)
    and the short-period mode longitudinal (w, q); in hover the yaw subsidence is lateral (r),
    the two slow oscillations are the longitudinal (theta, u) and the lateral (phi, v) phugoids,
    and the fast pair couples the roll and pitch subsidences (q, p); the real mode at -1.21,
    which meets Table 1's heave row, mixes heave and roll (p, w; 0.4 longitudinal)."""
    chars = {}
    for key in ("hover", "80"):
        lm = frozen[key]
        lam, ch = flight_modes_with_character(lm.A, lm.omega, lm.radius)
        chars[key] = sorted(zip(lam, ch), key=lambda e: (abs(e[0]), e[0].imag))
    dr = min(chars["80"], key=lambda e: abs(e[0] - (-0.54 + 2.53j)))[1]
    ph = min(chars["80"], key=lambda e: abs(e[0] - (-0.02 + 0.14j)))[1]
    sp = min(chars["80"], key=lambda e: abs(e[0] - (-0.03)))[1]
    rs = min(chars["80"], key=lambda e: abs(e[0] - (-1.19)))[1]
    pq = min(chars["80"], key=lambda e: abs(e[0] - (-0.99 + 2.03j)))[1]
    assert dr.kind == "lateral" and set(dr.main_states) == {"v", "r"}
    assert ph.kind == "longitudinal" and set(ph.main_states) == {"u", "theta"}
    assert sp.kind == "lateral" and "phi" in sp.main_states
    assert rs.kind == "lateral" and rs.main_states[0] == "p"
    assert pq.kind == "longitudinal" and set(pq.main_states) == {"w", "q"}
    h = {k: min(chars["hover"], key=lambda e: abs(e[0] - z))[1] for k, z in
         {"yaw": -0.14, "roll_heave": -1.21, "lon": 0.15 + 0.50j, "lat": 0.06 + 0.43j,
          "fast": -1.01 + 0.14j}.items()}
    assert h["yaw"].kind == "lateral" and h["yaw"].main_states[0] == "r"
    assert 0.3 < h["roll_heave"].longitudinal < 0.5
    assert set(h["roll_heave"].main_states) == {"p", "w"}
    assert h["lon"].longitudinal > 0.8 and h["lon"].main_states == ("theta", "u")
    assert h["lat"].longitudinal < 0.2 and h["lat"].main_states == ("phi", "v")
    assert set(h["fast"].main_states) == {"q", "p"}


def test_quasi_static_model_keeps_the_flight_modes(frozen):
    """Residualising the 32 rotor states moves no flight mode by more than 5 % in hover (the
    roll-heave mode, -1.21 -> -1.15) and 8 % at 80 kt (the roll subsidence, -1.19 -> -1.10):
    close, but not close enough, which is why the inverse problem takes its modes from the full
    A instead."""
    for key, tol in (("hover", 0.12), ("80", 0.10)):
        lm = frozen[key]
        full = flight_eigenvalues(lm.A, lm.omega, lm.radius)
        ev = np.linalg.eigvals(quasi_static(lm.A))
        ev = ev[(np.abs(ev) > 1e-6) & (ev.imag >= -1e-12)]
        for m in match_modes(ev, [[z.real, z.imag] for z in full]):
            assert abs(m.ours - m.target) / abs(m.target) < tol, (key, m)


def test_a_change_of_the_airframe_rows_is_the_same_change_of_the_quasi_static_model(frozen):
    lm = frozen["hover"]
    A = lm.A.copy()
    A[3, 3] += 0.7
    A[1, 5] -= 0.2
    dq = quasi_static(A) - quasi_static(lm.A)
    expected = np.zeros_like(dq)
    expected[3, 3], expected[1, 5] = 0.7, -0.2
    np.testing.assert_allclose(dq, expected, atol=1e-9)


def test_recovers_a_halved_roll_damping(frozen):
    """Targets made by halving L_p of our hover model: the smallest change found is that one,
    and no other derivative moves by more than a fifth of it."""
    lm = frozen["hover"]
    moved = lm.A.copy()
    moved[3, 3] -= 0.5 * quasi_static(lm.A)[3, 3]
    targets = [[z.real, z.imag] for z in flight_eigenvalues(moved, lm.omega, lm.radius)]
    res = required_derivatives(lm, targets, regularisation=0.05)
    assert res.residual_rms_before > 0.8  # the targets are a tolerance away from our modes ...
    assert res.residual_rms_after < 0.05  # ... and met after the change
    lp = res.get("L_p")
    assert res.requirements[0] is lp and lp.ratio == pytest.approx(0.5, abs=0.05)
    assert all(abs(r.change) < 0.2 * abs(lp.change) for r in res.requirements[1:])
    with pytest.raises(KeyError, match="L_p"):
        res.get("L_x")


def test_requirements_do_not_depend_on_the_velocity_unit(frozen):
    """The same model in ft/s (an exact change of variables) asks for the same ratios."""
    lm = frozen["hover"]
    ft = 1.0 / 0.3048
    T = np.ones(41)
    T[0:3] = ft
    lm_ft = dataclasses.replace(
        lm, A=T[:, None] * lm.A / T[None, :], x_trim=T * lm.x_trim, radius=lm.radius * ft
    )
    targets = [[0.1753, 0.5816], [0.0779, 0.4357], [-0.1514, 0], [-1.154, 0], [-0.9987, 0.3405]]
    si = required_derivatives(lm, targets, max_nfev=60)
    imperial = required_derivatives(lm_ft, targets, max_nfev=60)
    other = {r.name: r for r in imperial.requirements}
    for a in si.requirements:
        assert a.change == pytest.approx(other[a.name].change, abs=1e-3), a.name


def test_kinematic_part_is_minus_omega_cross_v():
    """d(V')/d(omega) of V' = -omega x V, checked against the cross product."""
    v = np.array([20.0, -1.0, 2.0])
    K = kinematic_part(v)
    for j in range(3):
        w = np.zeros(3)
        w[j] = 1.0
        np.testing.assert_allclose(K[:3, 3 + j], -np.cross(w, v))
    assert not K[3:].any() and not K[:, :3].any()


def test_mode_residuals_agree_with_the_match_rule():
    """Within tolerance <=> both residuals within 1; an entry without a flight mode of its own
    is scored against the nearest one (the vector keeps its length and order)."""
    t = complex(-1.0, 0.0)
    for o in (complex(-1.1, 0.2), complex(-1.0, 0.5), complex(1.0, 0.0), complex(-1.2, 0.0)):
        m = ModeMatch(t, o)
        assert m.ok == bool(np.all(np.abs(m.residual()) <= 1.0)), o
    targets = [[-1.0, 0.0], [-0.1, 1.0], [-3.0, 0.0]]
    r = mode_residuals(np.array([-1.05 + 0j, -0.1 + 1.02j]), targets)
    assert r.shape == (6,)
    first = [*ModeMatch(-1.0, -1.05).residual(), *ModeMatch(-0.1 + 1j, -0.1 + 1.02j).residual()]
    np.testing.assert_allclose(r[:4], first)
    np.testing.assert_allclose(r[4:], ModeMatch(-3.0, -1.05).residual())
    assert np.all(mode_residuals(np.array([]), targets) == 10.0)
