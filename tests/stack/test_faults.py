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
from _stack import domain_args, joint_array, launcher_cmd, read_bag, reaped, wait_for

pytest.importorskip("rclpy")
pytest.importorskip("rosbags")

#: Long enough that the run is still going when the test strikes.
DURATION = 120.0
DT = 1.0 / 27.0  # the tick of example 1 (Omega = 27 rad/s)


def _start(out: Path, env: dict[str, str], *mode: str) -> subprocess.Popen:
    return subprocess.Popen(
        launcher_cmd(
            "example1", "--out", str(out), *mode, "--duration", str(DURATION), "--no-plots",
            *domain_args(env),
        ),
        env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
    )  # fmt: skip


def _running(out: Path) -> bool:
    """The plant has passed its start-up handshake (tick 0 answered) and ticks."""
    log = out / "logs" / "heli_plant.log"
    return log.is_file() and "tick 0 answered" in log.read_text()


def _grid(n: int) -> np.ndarray:
    """The stamps of ticks 0..n-1, computed as the plant does (t_k = k dt, rounded to ns)."""
    from heli_msgs_py.convert import seconds_to_ns

    return np.array([seconds_to_ns(k * DT) for k in range(n)], dtype=np.int64)


def _check_recording(bag: Path, published: int, complete: bool) -> dict[str, int]:
    """Readable by rosbags, stamps on the tick grid and increasing, ending at the plant's last
    published tick; commands answer recorded measurements. ``complete``: no tick missing."""
    data = read_bag(bag)
    s_stamps, _ = joint_array(data["/heli/state"])
    clock = np.array([stamp for stamp, _ in data["/clock"]], dtype=np.int64)
    m_stamps, z = joint_array(data["/heli/measurement"])
    c_stamps, _ = joint_array(data["/heli/command"])
    assert len(s_stamps) > 10, "the run should have ticked before the fault"
    grid = _grid(published)
    for stamps in (s_stamps, m_stamps, c_stamps, clock):
        assert np.all(np.diff(stamps) > 0)
        assert set(stamps.tolist()) <= set(grid.tolist())
    assert s_stamps[-1] == m_stamps[-1] == grid[-1], "the recording must end where the plant did"
    assert set(c_stamps.tolist()) <= set(m_stamps.tolist())
    if complete:
        np.testing.assert_array_equal(s_stamps, grid)
        np.testing.assert_array_equal(m_stamps, grid)
        np.testing.assert_array_equal(clock, grid, err_msg="/clock")
        np.testing.assert_array_equal(c_stamps, grid[: len(c_stamps)])
    assert np.all(np.isfinite(z))
    return {t: len(v) for t, v in data.items()}


def _pid(line: str, name: str) -> int:
    """The pid of ``name`` in the launcher's "started NAME (pid N), ..." line."""
    match = re.search(rf"{name} \(pid (\d+)\)", line)
    assert match, f"no pid of {name} in the launcher's output: {line!r}"
    return int(match.group(1))


def _started_line(proc: subprocess.Popen) -> str:
    assert proc.stdout is not None
    for line in proc.stdout:
        if "started" in line:
            return line
    raise AssertionError("the launcher ended without starting the nodes")


def _published(stats: dict) -> int:
    """Ticks whose measurement the plant published (the advanced ones and one in flight)."""
    assert stats["measurements_published"] - stats["ticks"] in (0, 1)
    return stats["measurements_published"]


@pytest.mark.ros
def test_killing_the_mpc_node_ends_the_launch_naming_it(
    tmp_path: Path, ros_env: dict[str, str]
) -> None:
    out = tmp_path / "run"
    # lockstep (the plant then blocks waiting for the dead MPC), as fast as it goes
    proc = _start(out, ros_env, "--lockstep")
    with reaped(proc):
        wait_for(lambda: _running(out), 60, "the plant to start ticking", proc)
        pid = _pid(_started_line(proc), "heli_mpc")
        wait_for(lambda: (out / "bag").is_dir(), 10, "the bag directory")
        time.sleep(1.0)  # let it tick for a while
        os.kill(pid, signal.SIGKILL)
        rest, _ = proc.communicate(timeout=60)
    assert proc.returncode == 1, rest
    assert "node heli_mpc died (killed by SIGKILL)" in rest
    stats = json.loads((out / "plant_stats.json").read_text())
    assert not stats["finished"]
    # readable, every tick up to the kill, ending where the plant stopped
    _check_recording(out / "bag", _published(stats), complete=True)
    summary = json.loads((out / "summary.json").read_text())
    assert summary["dead_node"] == "heli_mpc"
    # the others were stopped cleanly (SIGINT), not killed
    assert summary["exit_codes"]["heli_plant"] == 0
    assert summary["exit_codes"]["heli_reference"] == 0
    assert summary["exit_codes"]["heli_recorder"] == 0


@pytest.mark.ros
def test_sigint_to_the_launcher_leaves_a_complete_recording(
    tmp_path: Path, ros_env: dict[str, str]
) -> None:
    out = tmp_path / "run"
    proc = _start(out, ros_env, "--rate", "5")  # a live run, 135 ticks per second
    with reaped(proc):
        wait_for(lambda: _running(out), 60, "the plant to start ticking", proc)
        wait_for(lambda: (out / "bag").is_dir(), 10, "the bag directory")
        time.sleep(1.0)  # let it tick for a while
        proc.send_signal(signal.SIGINT)
        rest, _ = proc.communicate(timeout=60)
    assert proc.returncode == 130, rest
    assert "interrupted by SIGINT" in rest
    summary = json.loads((out / "summary.json").read_text())
    assert all(code == 0 for code in summary["exit_codes"].values()), summary["exit_codes"]
    assert summary["recorder"].startswith("CLOSED")
    # complete: every tick the plant published up to the stop is in the recording
    stats = json.loads((out / "plant_stats.json").read_text())
    assert not stats["finished"] and stats["mode"] == "realtime"
    counts = _check_recording(out / "bag", _published(stats), complete=True)
    # the commands are a gap-free prefix of the ticks (above); at SIGINT the MPC may not answer
    # the last measurements in flight: at 135 ticks per second (7.4 ms) that is up to two, as
    # its measurement-to-command latency reaches 11.5 ms on this 2-core machine (make demo's
    # max; one run in about eight here had two)
    assert counts["/heli/measurement"] - counts["/heli/command"] in (0, 1, 2)
    # ... and the file was closed properly: metadata.yaml counts match what rosbags read
    recorded = summary["recording"]["topics"]
    assert recorded == {t: n for t, n in counts.items()}, (recorded, counts)


@pytest.mark.ros
def test_a_recorder_paused_for_a_second_still_records_every_tick(
    tmp_path: Path, ros_env: dict[str, str]
) -> None:
    """Uncapped lockstep (~500 ticks per wall second here) while the recorder process is stopped
    (SIGSTOP) for 1 s, as a CPU-starved recorder is: it falls hundreds of ticks behind, and the
    plant finishes meanwhile. The publishers' deep history keeps what it has not acknowledged,
    and the nodes wait at exit until it has: the recording is complete on every topic.
    (Before: keep_last 50 and a 2 s exit flush lost the last ~240 of 540 ticks.)"""
    out = tmp_path / "run"
    duration = 20.0  # 540 ticks
    proc = subprocess.Popen(
        launcher_cmd(
            "example1", "--out", str(out), "--lockstep", "--duration", str(duration),
            "--no-plots", *domain_args(ros_env),
        ),
        env=ros_env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
    )  # fmt: skip
    with reaped(proc):
        pid = _pid(_started_line(proc), "heli_recorder")
        wait_for(lambda: _running(out), 60, "the plant to start ticking", proc)
        os.kill(pid, signal.SIGSTOP)
        try:
            time.sleep(1.0)
        finally:
            os.kill(pid, signal.SIGCONT)
        rest, _ = proc.communicate(timeout=90)
    assert proc.returncode == 0, rest
    stats = json.loads((out / "plant_stats.json").read_text())
    n = stats["ticks"]
    assert stats["finished"] and n == round(duration / DT)
    counts = _check_recording(out / "bag", n, complete=True)
    for topic in ("/clock", "/heli/state", "/heli/measurement", "/heli/command",
                  "/heli/reference"):  # fmt: skip
        assert counts[topic] == n, (topic, counts)
