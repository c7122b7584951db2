"""Each node runs alone, as ``ros2 run`` would start it:
``<executable> --ros-args --params-file config/nodes/<node>.yaml -p name:=value``."""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

import numpy as np
import pytest
from _stack import BIN, NODE_CONFIG, ros_context, spin_until, stop

pytest.importorskip("rclpy")


def _node(exe: str, config: str, env: dict[str, str], *params: str) -> subprocess.Popen:
    args = [a for p in params for a in ("-p", p)]
    return subprocess.Popen(
        [str(BIN / exe), "--ros-args", "--params-file", str(NODE_CONFIG / config), *args],
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )


@pytest.mark.ros
def test_plant_alone_in_real_time_misses_every_deadline(
    tmp_path: Path, ros_env: dict[str, str]
) -> None:
    stats_file = tmp_path / "stats.json"
    proc = _node(
        "heli_plant_node",
        "plant.yaml",
        ros_env,
        "mode:=realtime",
        "rate:=4.0",
        "duration:=1.0",
        "wait_for_peers:=false",
        f"stats_file:={stats_file}",
    )
    out, _ = proc.communicate(timeout=60)
    assert proc.returncode == 0, out
    stats = json.loads(stats_file.read_text())
    assert stats["mode"] == "realtime" and stats["rate"] == 4.0
    assert stats["ticks"] == 27 and stats["finished"]
    # nobody answers: every tick keeps the previous (trim) input and counts a missed deadline
    assert stats["missed_deadlines"] == 27
    assert stats["latency_count"] == 0


@pytest.mark.ros
def test_plant_alone_in_lockstep_waits_for_its_command(ros_env: dict[str, str]) -> None:
    proc = _node(
        "heli_plant_node", "plant.yaml", ros_env, "wait_for_peers:=false", "command_timeout_s:=1.0"
    )
    out, _ = proc.communicate(timeout=60)
    assert proc.returncode == 3, out
    assert "no command stamped t=0.000000 s (tick 0) within 1.0 s" in out


@pytest.mark.ros
def test_reference_alone_answers_on_simulated_time(ros_env: dict[str, str]) -> None:
    from heli_mpc_node.scenario import load_scenario
    from heli_mpc_node.study import build_reference
    from heli_msgs_py.qos import profile
    from sensor_msgs.msg import JointState

    from heli_msgs_py import convert, topics

    scenario = load_scenario("example2")
    ref = build_reference(scenario)
    # wait_for_peers (the default): r(t_0) goes out once a subscriber (here: the test, in the
    # MPC's place) has matched, so it is not lost
    proc = _node("heli_reference_node", "reference.yaml", ros_env, "scenario:=example2")
    got: dict[int, np.ndarray] = {}
    try:
        with ros_context(ros_env, "ref_listener") as (node, ex):
            node.create_subscription(
                JointState,
                topics.REFERENCE,
                lambda m: got.__setitem__(
                    convert.parse_reference(m).stamp_ns, convert.parse_reference(m).values
                ),
                profile(topics.REFERENCE),
            )
            pub = node.create_publisher(JointState, topics.MEASUREMENT, profile(topics.MEASUREMENT))
            spin_until(
                ex,
                lambda: (
                    pub.get_subscription_count() >= 1
                    and node.count_publishers(topics.REFERENCE) >= 1
                ),
                60,
                "the reference node",
                proc,
            )
            spin_until(ex, lambda: len(got) >= 1, 20, "r(t_0), published unasked", proc)
            # a measurement at tick k makes r(t_{k+1}) due (one tick ahead); go past the
            # first step of example 2 (2.3 s)
            k_end = int(round(2.5 / scenario.dt))
            for k in range(k_end):
                stamp = convert.ns_to_stamp(convert.seconds_to_ns(k * scenario.dt))
                pub.publish(convert.measurement_msg(np.zeros(9), stamp))
                spin_until(ex, lambda k=k: len(got) >= k + 2, 20, f"reference {k + 1}", proc)
            k = k_end - 1
    finally:
        out = stop(proc)
    assert proc.returncode == 0, out
    stamps = sorted(got)
    assert stamps == [convert.seconds_to_ns(i * scenario.dt) for i in range(k + 2)]
    for i, ns in enumerate(stamps):
        np.testing.assert_array_equal(got[ns], ref.at(i * scenario.dt))
    assert not np.array_equal(got[stamps[0]], got[stamps[-1]]), "a step must have happened"


@pytest.mark.ros
def test_mpc_alone_takes_parameters_from_the_command_line(ros_env: dict[str, str]) -> None:
    from rcl_interfaces.srv import GetParameters

    proc = _node(
        "heli_mpc_node", "mpc.yaml", ros_env, "Q:=[2.0, 1.0, 1.0]", "wait_for_peers:=false"
    )
    try:
        with ros_context(ros_env, "asker") as (node, ex):
            client = node.create_client(GetParameters, "/heli_mpc/get_parameters")
            spin_until(ex, client.service_is_ready, 60, "the MPC node", proc)
            future = client.call_async(
                GetParameters.Request(names=["Q", "use_sim_time", "scenario"])
            )
            spin_until(ex, future.done, 10, "the reply", proc)
            q, sim, scen = future.result().values
    finally:
        out = stop(proc)
    assert proc.returncode == 0, out
    assert list(q.double_array_value) == [2.0, 1.0, 1.0]
    assert sim.bool_value is True  # from config/nodes/mpc.yaml
    assert scen.string_value == "example1"
    assert "controller ready" in out
