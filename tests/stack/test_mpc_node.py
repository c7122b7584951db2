"""The MPC node alone, driven by the test acting as plant and reference node: bad measurements
are rejected and counted while it keeps running; parameter changes are validated."""

from __future__ import annotations

import subprocess
from typing import Any

import numpy as np
import pytest
from _stack import BIN, NODE_CONFIG, ros_context, spin_until, stop

rclpy = pytest.importorskip("rclpy")

DT = 1.0 / 27.0


def _stamp_ns(k: int) -> int:
    return round(k * DT * 1e9)


class FakePlant:
    """Publishes measurements and references, collects commands and MPC diagnostics."""

    def __init__(self, node: Any) -> None:
        from diagnostic_msgs.msg import DiagnosticArray
        from heli_msgs_py.qos import profile
        from sensor_msgs.msg import JointState

        from heli_msgs_py import topics

        self.node = node
        self.pub_meas = node.create_publisher(
            JointState, topics.MEASUREMENT, profile(topics.MEASUREMENT)
        )
        self.pub_ref = node.create_publisher(
            JointState, topics.REFERENCE, profile(topics.REFERENCE)
        )
        self.commands: dict[int, np.ndarray] = {}
        self.diags: list[dict[str, str]] = []
        node.create_subscription(
            JointState, topics.COMMAND, self._on_command, profile(topics.COMMAND)
        )
        node.create_subscription(
            DiagnosticArray, topics.DIAGNOSTICS, self._on_diag, profile(topics.DIAGNOSTICS)
        )

    def _on_command(self, msg: Any) -> None:
        ns = msg.header.stamp.sec * 1_000_000_000 + msg.header.stamp.nanosec
        self.commands[ns] = np.asarray(msg.position, dtype=float)

    def _on_diag(self, msg: Any) -> None:
        for s in msg.status:
            if s.name == "heli_mpc":
                self.diags.append(
                    {kv.key: kv.value for kv in s.values}
                    | {"_message": s.message, "_level": s.level}
                )

    def connected(self) -> bool:
        return (
            self.pub_meas.get_subscription_count() >= 1
            and self.pub_ref.get_subscription_count() >= 1
            and self.node.count_publishers("/heli/command") >= 1
        )

    def reference(self, k: int, r: Any = (-0.2, 0.0, 0.0)) -> None:
        from heli_msgs_py import convert

        self.pub_ref.publish(
            convert.reference_msg(np.asarray(r), convert.ns_to_stamp(_stamp_ns(k)))
        )

    def measurement(self, k: int, z: Any, names: Any = None) -> None:
        from heli_plant_node.states import MEASURED
        from sensor_msgs.msg import JointState

        from heli_msgs_py import convert

        msg = JointState()  # built by hand: convert.measurement_msg would refuse bad values
        msg.header.stamp = convert.ns_to_stamp(_stamp_ns(k))
        msg.name = list(MEASURED if names is None else names)
        msg.position = [float(v) for v in z]
        self.pub_meas.publish(msg)


def _start_mpc(env: dict[str, str], *args: str) -> subprocess.Popen:
    return subprocess.Popen(
        [
            str(BIN / "heli_mpc_node"),
            "--ros-args",
            "--params-file",
            str(NODE_CONFIG / "mpc.yaml"),
            *args,
        ],
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )


def _trim_measurement() -> np.ndarray:
    from heli_mpc_node.scenario import load_scenario
    from heli_mpc_node.study import controller_model

    return np.asarray(controller_model(load_scenario("example1")).x_trim[:9], dtype=float)


@pytest.mark.ros
def test_bad_measurements_are_rejected_counted_and_held(ros_env: dict[str, str]) -> None:
    from heli_plant_node.states import MEASURED

    z = _trim_measurement()
    mpc = _start_mpc(ros_env)
    try:
        with ros_context(ros_env, "fake_plant") as (node, ex):
            fp = FakePlant(node)
            spin_until(ex, fp.connected, 60, "the MPC node", mpc)
            for k in range(6):
                fp.reference(k)
            fp.measurement(0, z)
            spin_until(ex, lambda: _stamp_ns(0) in fp.commands, 20, "command 0", mpc)
            u0 = fp.commands[_stamp_ns(0)]
            assert np.all(np.isfinite(u0))

            nan_z = z.copy()
            nan_z[3] = np.nan
            fp.measurement(1, nan_z)
            spin_until(ex, lambda: _stamp_ns(1) in fp.commands, 20, "the held command 1", mpc)
            np.testing.assert_array_equal(fp.commands[_stamp_ns(1)], u0)

            fp.measurement(2, z[:8], names=MEASURED[:8])  # wrong length
            spin_until(ex, lambda: _stamp_ns(2) in fp.commands, 20, "the held command 2", mpc)
            np.testing.assert_array_equal(fp.commands[_stamp_ns(2)], u0)

            fp.measurement(3, z)  # the MPC keeps running and solves again
            spin_until(ex, lambda: _stamp_ns(3) in fp.commands, 20, "command 3", mpc)
            spin_until(ex, lambda: len(fp.diags) >= 4, 10, "four diagnostics", mpc)
            assert mpc.poll() is None, "the MPC node must keep running"
    finally:
        out = stop(mpc)
    assert mpc.returncode == 0, out

    first, nan_diag, short_diag, last = fp.diags[:4]
    assert first["rejected_measurements"] == "0" and first["held"] == "false"
    assert nan_diag["rejected_measurements"] == "1" and nan_diag["held"] == "true"
    assert "position[3] (p)" in nan_diag["last_rejection"]
    assert "finite" in nan_diag["last_rejection"]
    assert nan_diag["_message"].startswith("holding last command")
    assert nan_diag["_level"] == b"\x01"  # WARN
    assert short_diag["rejected_measurements"] == "2" and short_diag["held"] == "true"
    assert "8 entries; expected 9" in short_diag["last_rejection"]
    assert last["rejected_measurements"] == "2" and last["steps"] == "2"
    assert "measurement rejected" in out


@pytest.mark.ros
def test_weight_changes_are_validated_and_applied(ros_env: dict[str, str]) -> None:
    from rcl_interfaces.srv import GetParameters, SetParameters
    from rclpy.parameter import Parameter

    z = _trim_measurement()
    mpc = _start_mpc(ros_env)
    try:
        with ros_context(ros_env, "tuner") as (node, ex):
            fp = FakePlant(node)
            setter = node.create_client(SetParameters, "/heli_mpc/set_parameters")
            getter = node.create_client(GetParameters, "/heli_mpc/get_parameters")
            spin_until(
                ex,
                lambda: fp.connected() and setter.service_is_ready() and getter.service_is_ready(),
                60,
                "the MPC node",
                mpc,
            )

            def call(client: Any, request: Any) -> Any:
                future = client.call_async(request)
                spin_until(ex, future.done, 10, "a parameter service reply", mpc)
                return future.result()

            def set_param(name: str, value: Any) -> Any:
                req = SetParameters.Request()
                req.parameters = [Parameter(name, value=value).to_parameter_msg()]
                return call(setter, req).results[0]

            def get_q() -> list[float]:
                req = GetParameters.Request(names=["Q"])
                return list(call(getter, req).values[0].double_array_value)

            assert get_q() == [1.0, 1.0, 1.0]  # example 1's weights
            bad = set_param("Q", [-1.0, 1.0, 1.0])
            assert not bad.successful
            assert "Q" in bad.reason and "positive" in bad.reason, bad.reason
            short = set_param("R", [1.0, 1.0])
            assert not short.successful and "R" in short.reason, short.reason
            frozen = set_param("scenario", "example2")
            assert not frozen.successful  # read-only once started
            assert get_q() == [1.0, 1.0, 1.0], "a refused change must change nothing"

            good = set_param("Q", [2.0, 1.0, 1.0])
            assert good.successful, good.reason
            assert get_q() == [2.0, 1.0, 1.0]
            fp.reference(0)
            fp.measurement(0, z)
            spin_until(ex, lambda: len(fp.diags) >= 1, 20, "diagnostics of step 0", mpc)
            assert fp.diags[0]["reconfigurations"] == "1"
            assert fp.diags[0]["held"] == "false"
    finally:
        out = stop(mpc)
    assert mpc.returncode == 0, out
    assert "parameter change refused" in out
