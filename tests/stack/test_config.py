"""Bad input stops start-up with a message naming it: malformed scenario YAML, an unknown
parameter, a value of the wrong type -- for the launcher and for each node run alone."""

from __future__ import annotations

import subprocess
from pathlib import Path

import pytest
from _stack import BIN, NODE_CONFIG, domain_args, launcher_cmd
from heli_plant_node.config_paths import config_dir

pytest.importorskip("rclpy")


def _run(argv: list[str], env: dict[str, str], timeout: float = 60) -> subprocess.CompletedProcess:
    return subprocess.run(argv, env=env, capture_output=True, text=True, timeout=timeout)


@pytest.fixture
def bad_scenarios(tmp_path: Path) -> dict[str, Path]:
    good = (config_dir("scenarios") / "example1.yaml").read_text()
    broken = tmp_path / "broken.yaml"
    broken.write_text("name: broken\nmpc: {Hp: 20, Hu: [2\n")  # unbalanced bracket
    unknown = tmp_path / "unknown_key.yaml"
    unknown.write_text(good + "\nwarp_drive: 9\n")
    return {"broken": broken, "unknown": unknown}


def test_launcher_refuses_malformed_scenario(
    tmp_path: Path, ros_env: dict[str, str], bad_scenarios: dict[str, Path]
) -> None:
    for kind, needle in (("broken", "not valid YAML"), ("unknown", "warp_drive")):
        path = bad_scenarios[kind]
        proc = _run(
            launcher_cmd(str(path), "--out", str(tmp_path / kind), *domain_args(ros_env)), ros_env
        )
        assert proc.returncode == 2, proc.stdout + proc.stderr
        assert needle in proc.stderr, proc.stderr
        assert path.name in proc.stderr
        assert "Traceback" not in proc.stderr
        assert not (tmp_path / kind / "bag").exists(), "nothing may start"


def test_node_alone_refuses_malformed_scenario(
    ros_env: dict[str, str], bad_scenarios: dict[str, Path]
) -> None:
    path = bad_scenarios["unknown"]
    proc = _run(
        [
            str(BIN / "heli_reference_node"),
            "--ros-args",
            "--params-file",
            str(NODE_CONFIG / "reference.yaml"),
            "-p",
            f"scenario:={path}",
        ],
        ros_env,
    )
    assert proc.returncode == 2, proc.stdout + proc.stderr
    assert "warp_drive" in proc.stderr and "Traceback" not in proc.stderr


@pytest.mark.parametrize(
    ("exe", "config", "args", "needles"),
    [
        (
            "heli_plant_node",
            "plant.yaml",
            ["-p", "warp:=9"],
            ["unknown parameter 'warp'", "heli_plant"],
        ),
        (
            "heli_mpc_node",
            "mpc.yaml",
            ["-p", "Qq:=[1.0, 1.0, 1.0]"],
            ["unknown parameter 'Qq'", "heli_mpc"],
        ),
        ("heli_plant_node", "plant.yaml", ["-p", "rate:=fast"], ["'rate'", "expected a number"]),
        ("heli_plant_node", "plant.yaml", ["-p", "mode:=turbo"], ["'mode'", "lockstep"]),
        ("heli_plant_node", "plant.yaml", ["-p", "rate:=-2.0"], ["'rate'", "> 0"]),
    ],
)
def test_node_refuses_bad_parameter(
    exe: str, config: str, args: list[str], needles: list[str], ros_env: dict[str, str]
) -> None:
    proc = _run(
        [str(BIN / exe), "--ros-args", "--params-file", str(NODE_CONFIG / config), *args], ros_env
    )
    assert proc.returncode == 2, proc.stdout + proc.stderr
    for needle in needles:
        assert needle in proc.stderr, proc.stderr
    assert "Traceback" not in proc.stderr


def test_unknown_parameter_in_a_params_file_stops_the_launch(
    tmp_path: Path, ros_env: dict[str, str]
) -> None:
    extra = tmp_path / "extra.yaml"
    extra.write_text("heli_mpc:\n  ros__parameters:\n    horizon_typo: 30\n")
    proc = _run(
        launcher_cmd(
            "example1",
            "--out",
            str(tmp_path / "run"),
            "--params-file",
            str(extra),
            "--no-plots",
            *domain_args(ros_env),
        ),
        ros_env,
        120,
    )
    assert proc.returncode == 2, proc.stdout + proc.stderr
    text = proc.stdout + proc.stderr
    assert "node heli_mpc refused to start" in text
    assert "unknown parameter 'horizon_typo'" in text


def test_invalid_initial_weight_stops_the_mpc_node(ros_env: dict[str, str]) -> None:
    proc = _run(
        [
            str(BIN / "heli_mpc_node"),
            "--ros-args",
            "--params-file",
            str(NODE_CONFIG / "mpc.yaml"),
            "-p",
            "R:=[1.0, -1.0, 1.0, 1.0]",
        ],
        ros_env,
    )
    assert proc.returncode == 2, proc.stdout + proc.stderr
    assert "R" in proc.stderr and "positive" in proc.stderr, proc.stderr
