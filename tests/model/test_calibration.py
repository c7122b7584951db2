"""tools/calibrate_model.py: the YAML holds what the fit gives (issue: "its result is what the YAML
holds"), and the fit finds it again from neutral starting values."""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml
from heli_plant_node.config_paths import config_dir

ROOT = Path(__file__).resolve().parents[2]
TOOL = ROOT / "tools" / "calibrate_model.py"
#: "  name   old ->   new" (stages 2 and 2b) or "  name -> new" (stage 1)
LINE = re.compile(r"^\s+([a-z_0-9]+)\s+(?:[-+0-9.e]+\s+)?->\s+([-+0-9.e]+)\s*$", re.M)


def _run(env: dict | None = None, *args: str) -> str:
    out = subprocess.run(
        [sys.executable, str(TOOL), "--config", "paper", *args],
        capture_output=True,
        text=True,
        env={**os.environ, **(env or {})},
        timeout=600,
        check=True,
    )
    return out.stdout


def _values(path: Path) -> dict[str, float]:
    raw = yaml.safe_load(path.read_text())["parameters"]
    return {k: float(v["value"]) for k, v in raw.items()}


def _close(a: float, b: float) -> bool:
    # stage 1 prints 4 decimals, the others 6 significant digits
    return abs(a - b) <= 1e-3 * max(abs(b), 0.1)


def test_the_paper_yaml_is_a_fixed_point_of_the_default_calibration():
    """A default run (stages 1, 2 and 2b) from the YAML proposes the YAML's values again (the
    drag rise within 5e-4: stage 1's cost is nearly flat in it, see the slow test below)."""
    stdout = _run()
    fitted = dict((k, float(v)) for k, v in LINE.findall(stdout))
    assert {"segment_fraction_1", "hub_x", "tailplane_incidence", "fin_area", "hub_height"} <= set(
        fitted
    )
    yaml_values = _values(config_dir("helicopter") / "puma_paper.yaml")
    moved = {k: (yaml_values[k], v) for k, v in fitted.items() if not _close(v, yaml_values[k])}
    assert set(moved) <= {"drag_rise"}, moved
    assert fitted["drag_rise"] == pytest.approx(yaml_values["drag_rise"], abs=5e-4)
    assert "within tolerance 10 -> 10 of 10" in stdout


@pytest.mark.slow
def test_the_calibration_finds_the_yaml_again_from_neutral_values(tmp_path):
    """Seventeen fitted values reset to round, neutral numbers (the fuselage line at its former
    assumed place, 5 m to the nose through the cg; the hub at Padfield's 2.157 m); four default
    runs with --write (in a copy of config/) land on the committed values within 1e-3, except
    the drag rise: stage 1's cost is nearly flat in it (within 5e-4)."""
    cfg = tmp_path / "config"
    shutil.copytree(config_dir(), cfg)
    path = cfg / "helicopter" / "puma_paper.yaml"
    committed = _values(path)
    start = {
        "hub_x": 0.0, "lag_spring": 4e5, "bend_spring_2": 2e5, "tail_thrust_gain": 3e4,
        "fuselage_cd_friction": 0.05, "tailplane_incidence": 0.0, "fuselage_cd_pressure": 0.5,
        "fin_area": 1.395, "lag_damper": 2000.0, "bend_spring_1": 1.5e5, "bend_damper_1": 1000.0,
        "drag_rise": 0.05, "segment_fraction_1": 0.3, "segment_fraction_2": 0.35,
        "fuselage_nose_x": 5.0, "fuselage_nose_z": 0.0, "hub_height": 2.157,
    }  # fmt: skip
    text = path.read_text()
    for key, value in start.items():
        text, n = re.subn(rf"(  {key}: {{value: )[-+0-9.e]+", rf"\g<1>{value!r}", text)
        assert n == 1, key
    path.write_text(text)
    for _ in range(4):
        stdout = _run({"HELI_CONFIG_DIR": str(cfg)}, "--write")
    assert "within tolerance 10 -> 10 of 10" in stdout
    found = _values(path)
    moved = {k: (committed[k], found[k]) for k in start if not _close(found[k], committed[k])}
    assert set(moved) <= {"drag_rise"}, moved
    assert found["drag_rise"] == pytest.approx(committed["drag_rise"], abs=5e-4)


@pytest.mark.slow
def test_what_the_joint_fit_reaches_and_what_it_costs():
    """Stage 4 (every unpublished or C/D-graded value at once, tools/calibrate_model.py --joint)
    from the YAML, measured 2026-12-17: fitted to eq. 25 and Table 1 it meets 10 of 10 and every
    appendix B_p entry with the hub lever where stage 2b puts it (about 1.0 m, inside its
    bounds), at the price of eight values on their bounds (the lag damper, the tail arm, height
    and hub drag among them), so the YAML keeps the staged fit.  With Padfield's hub height
    held (--with-bp --set hub_height=2.157) it meets 7 of 10 and every B_p entry, with the lag
    damper on its bound: the lever, not the other values, is what Table 1 asks for."""
    free = _run(None, "--joint", "--max-nfev", "60")
    b_all = "appendix B_p entries above 1e-2 within 10 %: 34 of 34"
    assert f"within tolerance 10 of 10; {b_all}" in free
    last = free.splitlines()[-1]
    assert "hub_height" not in last and "lag_damper" in last  # on a bound
    held = _run(None, "--joint", "--with-bp", "--set", "hub_height=2.157", "--max-nfev", "60")
    assert "within tolerance 7 of 10; appendix B_p entries above 1e-2 within 10 %: 34 of 34" in held
    last = held.splitlines()[-1]
    assert "lag_damper" in last and "hub_height" not in last


@pytest.mark.parametrize(
    "arg, says",
    [
        ("fuselage_downwash_factor=-1", "fuselage_downwash_factor: must be >= 0"),
        ("nonsense=1", "unknown key(s) nonsense"),
        ("hub_height", "give KEY=NUMBER"),
        ("hub_height=tall", "give KEY=NUMBER"),
    ],
)
def test_a_bad_held_value_gets_one_line_not_a_traceback(arg, says):
    out = subprocess.run(
        [sys.executable, str(TOOL), "--set", arg], capture_output=True, text=True, timeout=120
    )
    assert out.returncode == 2
    assert says in out.stderr and "Traceback" not in out.stderr
