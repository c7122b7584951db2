"""numpy <-> message conversions: exact round trips, stamps, and rejection of bad input."""

from __future__ import annotations

import math

import numpy as np
import pytest

pytest.importorskip("sensor_msgs")

from heli_msgs_py.convert import MessageError  # noqa: E402
from heli_plant_node.states import INPUT_NAMES, MEASURED, STATE_NAMES  # noqa: E402
from rclpy.serialization import deserialize_message, serialize_message  # noqa: E402
from sensor_msgs.msg import JointState  # noqa: E402

from heli_msgs_py import convert  # noqa: E402

RNG = np.random.default_rng(7)

CASES = [
    (convert.state_msg, convert.parse_state, STATE_NAMES),
    (convert.measurement_msg, convert.parse_measurement, MEASURED),
    (convert.reference_msg, convert.parse_reference, ("phi", "theta", "psi")),
    (convert.command_msg, convert.parse_command, INPUT_NAMES),
]


@pytest.mark.parametrize("build,parse,names", CASES, ids=["state", "meas", "ref", "cmd"])
def test_vector_round_trip_through_cdr(build, parse, names) -> None:
    values = RNG.normal(size=len(names)) * 10.0 ** RNG.integers(-8, 3, size=len(names))
    t = 1234 / 27.0
    msg = build(values, t)
    assert list(msg.name) == list(names)
    back = deserialize_message(serialize_message(msg), JointState)
    got = parse(back)
    np.testing.assert_array_equal(got.values, values)  # float64 travels exactly
    assert got.stamp_ns == round(t * 1e9)
    assert got.t == pytest.approx(t, abs=1e-9)
    assert msg.header.stamp.nanosec < 1_000_000_000


def test_stamps_ns_exact_and_copied() -> None:
    z = convert.measurement_msg(np.zeros(9), 5 / 27.0)
    assert convert.stamp_to_ns(z.header.stamp) == 185185185  # 5/27 s rounded to the ns
    u = convert.command_msg(np.zeros(4), z.header.stamp)  # command answers z: the same stamp
    assert (u.header.stamp.sec, u.header.stamp.nanosec) == (z.header.stamp.sec,
                                                             z.header.stamp.nanosec)
    assert u.header.stamp is not z.header.stamp
    assert convert.stamp_to_ns(convert.ns_to_stamp(3_000_000_007)) == 3_000_000_007
    assert convert.parse_clock(convert.clock_msg(2.5)) == 2_500_000_000
    with pytest.raises(MessageError, match="simulated time starts at 0"):
        convert.clock_msg(-1.0)
    with pytest.raises(MessageError, match="must be finite"):
        convert.clock_msg(math.nan)


@pytest.mark.parametrize(
    "values,field",
    [
        (np.zeros(8), "position has shape (8,); expected (9,)"),
        (np.zeros((9, 1)), "position has shape (9, 1)"),
        (np.r_[np.zeros(3), np.nan, np.zeros(5)], "position[3] (p) is nan"),
        (np.r_[np.zeros(8), np.inf], "position[8] (psi) is inf"),
    ],
)
def test_building_rejects_bad_vectors(values, field) -> None:
    with pytest.raises(MessageError) as err:
        convert.measurement_msg(values, 0.0)
    assert str(err.value).startswith("measurement: ")
    assert field in str(err.value)


def _measurement() -> JointState:
    return convert.measurement_msg(np.arange(9.0), 1.0)


def test_parsing_rejects_bad_messages() -> None:
    cases = []
    m = _measurement()
    m.position = np.arange(8.0).tolist()
    cases.append((m, "position", "has 8 entries; expected 9"))
    m = _measurement()
    m.position[4] = math.nan
    cases.append((m, "position[4] (q)", "is nan"))
    m = _measurement()
    m.position[0] = -math.inf
    cases.append((m, "position[0] (u)", "is -inf"))
    m = _measurement()
    m.name = list(MEASURED[:-1])
    cases.append((m, "name", "has 8 entries; expected 9"))
    m = _measurement()
    m.name = ["v", "u", *MEASURED[2:]]
    cases.append((m, "name[0]", "misordered: 'v' belongs at index 1"))
    m = _measurement()
    m.name = [*MEASURED[:-1], "yaw"]
    cases.append((m, "name[8]", "is 'yaw'; expected 'psi'"))
    m = _measurement()
    m.velocity = [0.0, 1.0]
    cases.append((m, "velocity", "has 2 entries; expected 0 or 9"))
    for msg, field, problem in cases:
        with pytest.raises(MessageError) as err:
            convert.parse_measurement(msg)
        assert err.value.what == "measurement"
        assert err.value.field == field
        assert problem in str(err.value), str(err.value)
    # a state message is not a measurement
    with pytest.raises(MessageError, match="name has 41 entries; expected 9"):
        convert.parse_measurement(convert.state_msg(np.zeros(41), 0.0))
    # MessageError is a ValueError: a node can catch either
    assert issubclass(MessageError, ValueError)


def test_diagnostics_round_trip_and_validation() -> None:
    from diagnostic_msgs.msg import DiagnosticArray

    status = convert.diagnostic_status(
        "heli_mpc_node",
        {"solve_time_s": 0.000123456789, "status": "solved", "held": False, "missed": 3,
         "active": ["theta_0_max", "phi_min"], "slack": np.float64(0.25)},
        level=convert.WARN, message="slack active",
    )
    msg = convert.diagnostic_array(2.0, [status])
    back = deserialize_message(serialize_message(msg), DiagnosticArray)
    stamp, parsed = convert.parse_diagnostics(back)
    assert stamp == 2_000_000_000
    node = parsed["heli_mpc_node"]
    assert node["level"] == convert.WARN and node["message"] == "slack active"
    assert node["values"] == {"solve_time_s": "0.000123456789", "status": "solved",
                              "held": "false", "missed": "3",
                              "active": "theta_0_max,phi_min", "slack": "0.25"}
    assert float(node["values"]["solve_time_s"]) == 0.000123456789
    assert convert.level_name(node["level"]) == "WARN"
    with pytest.raises(MessageError, match=r"level is 7"):
        convert.diagnostic_status("x", {}, level=7)
    with pytest.raises(MessageError, match="status.name is empty"):
        convert.diagnostic_status("", {})
    dup = convert.diagnostic_status("x", {"a": 1})
    dup.values = [*dup.values, *dup.values]
    with pytest.raises(MessageError, match="repeats key 'a'"):
        convert.parse_diagnostics(convert.diagnostic_array(0.0, [dup]))
