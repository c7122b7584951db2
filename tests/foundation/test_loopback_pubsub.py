"""Two processes exchange a message over loopback DDS with the fixture's domain id."""

from __future__ import annotations

import subprocess
import sys
import textwrap

import pytest

pytest.importorskip("rclpy")

SUB = textwrap.dedent(
    """
    import sys, rclpy
    from std_msgs.msg import String
    rclpy.init()
    node = rclpy.create_node("foundation_sub")
    got = []
    node.create_subscription(String, "/foundation_chatter", lambda m: got.append(m.data), 10)
    print("ready", flush=True)
    deadline = node.get_clock().now().nanoseconds + 20_000_000_000
    while not got and node.get_clock().now().nanoseconds < deadline:
        rclpy.spin_once(node, timeout_sec=0.1)
    print("got:" + (got[0] if got else ""), flush=True)
    node.destroy_node(); rclpy.shutdown()
    sys.exit(0 if got else 1)
    """
)

PUB = textwrap.dedent(
    """
    import rclpy, time
    from std_msgs.msg import String
    rclpy.init()
    node = rclpy.create_node("foundation_pub")
    pub = node.create_publisher(String, "/foundation_chatter", 10)
    for i in range(200):
        pub.publish(String(data="hello-loopback"))
        rclpy.spin_once(node, timeout_sec=0.05)
    node.destroy_node(); rclpy.shutdown()
    """
)


@pytest.mark.ros
def test_pub_sub_two_processes_on_loopback(ros_env: dict[str, str]) -> None:
    assert ros_env["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "LOCALHOST"
    sub = subprocess.Popen(
        [sys.executable, "-c", SUB], env=ros_env, stdout=subprocess.PIPE, text=True
    )
    assert sub.stdout is not None
    assert sub.stdout.readline().strip() == "ready"
    pub = subprocess.Popen([sys.executable, "-c", PUB], env=ros_env)
    try:
        out, _ = sub.communicate(timeout=40)
    finally:
        pub.kill()
        pub.wait()
    assert sub.returncode == 0
    assert "got:hello-loopback" in out


@pytest.mark.ros
def test_other_domain_does_not_hear(ros_env: dict[str, str]) -> None:
    other = dict(ros_env)
    other["ROS_DOMAIN_ID"] = str((int(ros_env["ROS_DOMAIN_ID"]) % 100) + 1)
    sub_code = SUB.replace("20_000_000_000", "4_000_000_000")
    sub = subprocess.Popen(
        [sys.executable, "-c", sub_code], env=ros_env, stdout=subprocess.PIPE, text=True
    )
    assert sub.stdout is not None
    assert sub.stdout.readline().strip() == "ready"
    pub = subprocess.Popen([sys.executable, "-c", PUB], env=other)
    try:
        out, _ = sub.communicate(timeout=40)
    finally:
        pub.kill()
        pub.wait()
    assert sub.returncode == 1, "a publisher on another domain id must not be heard"
