"""Faults during a launch: a node killed mid-run, and Ctrl-C (SIGINT) to the launcher."""

from __future__ import annotations

import json
import os
import re
import signal
import subprocess
import time
from pathlib import Path

import numpy as np
import pytest
from _stack import domain_args, joint_array, launcher_cmd, read_bag, wait_for

pytest.importorskip("rclpy")
pytest.importorskip("rosbags")

#: Long enough that the run is still going when the test strikes (lockstep, ~10x real time).
DURATION = 120.0


def _start(out: Path, env: dict[str, str]) -> subprocess.Popen:
    return subprocess.Popen(
        launcher_cmd(
            "example1",
            "--out",
            str(out),
            "--lockstep",
            "--duration",
            str(DURATION),
            "--no-plots",
            *domain_args(env),
        ),
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )


def _running(out: Path) -> bool:
    """The plant has passed its start-up handshake (tick 0 answered) and ticks."""
    log = out / "logs" / "heli_plant.log"
    return log.is_file() and "tick 0 answered" in log.read_text()


def _check_recording(bag: Path) -> dict[str, int]:
    """Readable by rosbags; per tick state, measurement; commands answer measurements."""
    data = read_bag(bag)
    s_stamps, _ = joint_array(data["/heli/state"])
    m_stamps, z = joint_array(data["/heli/measurement"])
    c_stamps, _ = joint_array(data["/heli/command"])
    assert len(s_stamps) > 10, "the run should have ticked before the fault"
    np.testing.assert_array_equal(s_stamps, m_stamps)
    assert np.all(np.diff(s_stamps) > 0)
    # every command answers a recorded measurement, in order; at most the last one is missing
    np.testing.assert_array_equal(c_stamps, m_stamps[: len(c_stamps)])
    assert len(m_stamps) - len(c_stamps) in (0, 1)
    assert np.all(np.isfinite(z))
    return {t: len(v) for t, v in data.items()}


@pytest.mark.ros
def test_killing_the_mpc_node_ends_the_launch_naming_it(
    tmp_path: Path, ros_env: dict[str, str]
) -> None:
    out = tmp_path / "run"
    proc = _start(out, ros_env)
    try:
        wait_for(lambda: _running(out), 60, "the plant to start ticking", proc)
        first = ""
        assert proc.stdout is not None
        while "started" not in first:
            first = proc.stdout.readline()
        pid = int(re.search(r"heli_mpc \(pid (\d+)\)", first).group(1))
        wait_for(lambda: (out / "bag").is_dir(), 10, "the bag directory")
        time.sleep(1.0)  # let it tick for a while
        os.kill(pid, signal.SIGKILL)
        rest, _ = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert proc.returncode == 1, rest
    assert "node heli_mpc died (killed by SIGKILL)" in rest
    counts = _check_recording(out / "bag")
    summary = json.loads((out / "summary.json").read_text())
    assert summary["dead_node"] == "heli_mpc"
    # the others were stopped cleanly (SIGINT), not killed
    assert summary["exit_codes"]["heli_plant"] == 0
    assert summary["exit_codes"]["heli_reference"] == 0
    assert summary["exit_codes"]["heli_recorder"] == 0
    # the plant stopped where the recording ends
    stats = json.loads((out / "plant_stats.json").read_text())
    assert not stats["finished"]
    assert counts["/heli/state"] in (stats["ticks"], stats["ticks"] + 1)


@pytest.mark.ros
def test_sigint_to_the_launcher_leaves_a_complete_recording(
    tmp_path: Path, ros_env: dict[str, str]
) -> None:
    out = tmp_path / "run"
    proc = _start(out, ros_env)
    try:
        wait_for(lambda: _running(out), 60, "the plant to start ticking", proc)
        wait_for(lambda: (out / "bag").is_dir(), 10, "the bag directory")
        time.sleep(1.0)  # let it tick for a while
        proc.send_signal(signal.SIGINT)
        rest, _ = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert proc.returncode == 130, rest
    assert "interrupted by SIGINT" in rest
    counts = _check_recording(out / "bag")
    summary = json.loads((out / "summary.json").read_text())
    assert all(code == 0 for code in summary["exit_codes"].values()), summary["exit_codes"]
    assert summary["recorder"].startswith("CLOSED")
    # complete: the recording holds every tick the plant published (its own count) ...
    stats = json.loads((out / "plant_stats.json").read_text())
    assert counts["/heli/state"] in (stats["ticks"], stats["ticks"] + 1)
    # (/clock has the ROS default QoS, keep_last 10: a stalled recorder may miss a few; the
    # per-tick data topics are keep_last 50 and checked complete)
    assert 0 < counts["/clock"] <= counts["/heli/state"]
    # ... and the file was closed properly: metadata.yaml counts match what rosbags read
    recorded = summary["recording"]["topics"]
    assert recorded == {t: n for t, n in counts.items()}, (recorded, counts)
