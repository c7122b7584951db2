"""A test peer: publishes N ticks of known values on the stack's topics (run as a subprocess).

    python peer_publisher.py N [--period S] [--all] [--subscribers K]

Tick k (t_k = k / 27 s) carries the values of :func:`values` so a reader can check every number.
With ``--all`` it publishes every run topic (state, measurement, reference, command, /clock,
/diagnostics); otherwise only /heli/state. It waits until each publisher sees K subscriptions,
prints ``acked k`` after tick ``--ack-at`` once the subscribers acknowledged ticks 0..k, and
``SENT N`` at the end (after waiting for the acknowledgement of everything).
"""

from __future__ import annotations

import argparse
import sys
import time

import numpy as np

DT = 1.0 / 27.0


def values(k: int, n: int, offset: float = 0.0) -> np.ndarray:
    """Known, non-round values of tick k (n entries): exact float64 round-trips are checked."""
    i = np.arange(n)
    return np.sin(0.37 * k + 1.3 * i + offset) + 1e-3 * k


def main() -> int:
    import rclpy
    from rclpy.duration import Duration
    from rosgraph_msgs.msg import Clock
    from sensor_msgs.msg import JointState

    from heli_msgs_py import convert, qos
    from heli_msgs_py import topics as tp

    parser = argparse.ArgumentParser()
    parser.add_argument("n", type=int)
    parser.add_argument("--period", type=float, default=0.002)
    parser.add_argument("--all", action="store_true")
    parser.add_argument("--subscribers", type=int, default=1)
    parser.add_argument("--ack-at", type=int, default=-1)
    args = parser.parse_args()

    rclpy.init()
    node = rclpy.create_node("test_peer_publisher")
    pubs = {tp.STATE: node.create_publisher(JointState, tp.STATE, qos.profile(tp.STATE))}
    if args.all:
        from diagnostic_msgs.msg import DiagnosticArray

        for topic in (tp.MEASUREMENT, tp.REFERENCE, tp.COMMAND):
            pubs[topic] = node.create_publisher(JointState, topic, qos.profile(topic))
        pubs[tp.CLOCK] = node.create_publisher(Clock, tp.CLOCK, qos.profile(tp.CLOCK))
        pubs[tp.DIAGNOSTICS] = node.create_publisher(
            DiagnosticArray, tp.DIAGNOSTICS, qos.profile(tp.DIAGNOSTICS)
        )
    deadline = time.monotonic() + 15
    while any(p.get_subscription_count() < args.subscribers for p in pubs.values()):
        if time.monotonic() > deadline:
            print("no subscriber", flush=True)
            return 1
        rclpy.spin_once(node, timeout_sec=0.02)
    time.sleep(0.2)  # matched on our side; give the reader side a moment too

    for k in range(args.n):
        t = k * DT
        pubs[tp.STATE].publish(convert.state_msg(values(k, 41), t))
        if args.all:
            pubs[tp.CLOCK].publish(convert.clock_msg(t))
            z = convert.measurement_msg(values(k, 9, 0.5), t)
            pubs[tp.MEASUREMENT].publish(z)
            pubs[tp.REFERENCE].publish(convert.reference_msg(values(k, 3, 1.0), t))
            pubs[tp.COMMAND].publish(convert.command_msg(values(k, 4, 2.0), z.header.stamp))
            status = convert.diagnostic_status(
                "heli_mpc_node", {"solve_time_s": 1e-4 * k, "status": "solved", "tick": k,
                                  "active": ["theta_0_max", "phi_min"]},
            )
            pubs[tp.DIAGNOSTICS].publish(convert.diagnostic_array(t, [status]))
        if k == args.ack_at:
            t0 = time.monotonic()
            for p in pubs.values():
                p.wait_for_all_acked(Duration(seconds=10))
            print(f"acked {k} after {time.monotonic() - t0:.2f} s", flush=True)
        time.sleep(args.period)
    t0 = time.monotonic()
    for p in pubs.values():
        p.wait_for_all_acked(Duration(seconds=10))
    print(f"SENT {args.n} (acked after {time.monotonic() - t0:.2f} s)", flush=True)
    node.destroy_node()
    rclpy.shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main())
