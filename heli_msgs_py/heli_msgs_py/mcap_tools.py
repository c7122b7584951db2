"""``heli mcap inspect|export|replay|plot``: tools for the recordings of a run (rosbag2 MCAP).

Command line (``main(argv) -> int``; PATH is a ``.mcap`` file or a rosbag2 directory)::

    heli mcap inspect PATH [--json]                 topics, types, counts, rates, duration
    heli mcap export  PATH --out DIR [--json]       one CSV per topic, named columns
    heli mcap replay  PATH [--rate R] [--timeline sim|log] [--topics T ...] [--delay S]
                           [--wait-subscribers K] [--no-clock] [--ros-args ...]
                                                    republish the recorded bytes (needs rclpy)
    heli mcap plot    PATH --out DIR [--scenario NAME|YAML]
                                                    the study's figures (heli_mpc_node.plots)

Python API (reading needs only the ``mcap`` and ``mcap-ros2-support`` packages, no ROS):

- ``read_run(path) -> dict[str, np.ndarray]``: the run on its tick grid (the sorted union of the
  stamps of state, measurement, reference and command): ``t`` (N,) s, ``stamp_ns`` (N,) int64,
  ``state`` (N, 41), ``measurement`` (N, 9), ``reference`` (N, 3), ``command`` (N, 4), entries that
  a tick lacks are NaN; ``<key>_count`` (int arrays of shape ()) = messages seen per topic.
  ``command[k]`` is the command whose stamp is t_k (the one answering measurement k).
- ``bag_info(path) -> dict``: what ``inspect`` prints (``--json`` prints this dict): files,
  size_bytes, profile, library, has_summary, message_count, start_ns, end_ns, duration_s (receive
  times), sim_start_s/sim_end_s (from /clock, None without it), topics [{topic, type, count,
  rate_hz, serialization_format, offered_qos_profiles}].
- ``iter_messages(path, topics=None)``: ``(topic, type, log_ns, publish_ns, decoded)`` in log
  time order; decoded objects have the message's fields as attributes.
- ``export_csv(path, out_dir) -> list[Path]``.
- ``McapToolError``: a path that is no recording, a missing topic (names it).

A file whose summary is missing (the writer was killed) is read linearly up to its last complete
record; ``inspect`` then says "no summary".
"""

from __future__ import annotations

import argparse
import csv
import json
import sys
import time
from collections.abc import Iterable, Iterator, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from heli_msgs_py import topics as tp

_NS = 1_000_000_000
RUN_KEYS = {
    "state": (tp.STATE, tp.spec(tp.STATE).entry_names),
    "measurement": (tp.MEASUREMENT, tp.spec(tp.MEASUREMENT).entry_names),
    "reference": (tp.REFERENCE, tp.spec(tp.REFERENCE).entry_names),
    "command": (tp.COMMAND, tp.spec(tp.COMMAND).entry_names),
}


class McapToolError(RuntimeError):
    """A recording that cannot be used as asked."""


# --------------------------------------------------------------------------- reading


def mcap_files(path: str | Path) -> list[Path]:
    """The MCAP files of a recording: the file itself, or a rosbag2 directory's files."""
    path = Path(path)
    if path.is_file():
        return [path]
    if not path.is_dir():
        raise McapToolError(f"{path}: no such file or directory")
    meta = path / "metadata.yaml"
    if meta.is_file():
        try:
            info = yaml.safe_load(meta.read_text())["rosbag2_bagfile_information"]
            files = [path / p for p in info.get("relative_file_paths", [])]
            if files and all(f.is_file() for f in files):
                return files
        except (yaml.YAMLError, KeyError, TypeError):
            pass
    files = sorted(path.glob("*.mcap"))
    if not files:
        raise McapToolError(f"{path}: a directory without .mcap files (not a recording)")
    return files


_MAGIC = b"\x89MCAP0\r\n"


def is_complete(file: Path) -> bool:
    """Whether an MCAP file ends with the closing magic (its writer finished it)."""
    size = file.stat().st_size
    if size < 2 * len(_MAGIC):
        return False
    with open(file, "rb") as fh:
        fh.seek(size - len(_MAGIC))
        return fh.read() == _MAGIC


def _reader(stream: Any, complete: bool = True) -> Any:
    """A seeking reader (uses the summary) or, for an unfinished file, a linear one."""
    from mcap.reader import NonSeekingReader, make_reader

    return make_reader(stream) if complete else NonSeekingReader(stream)


def _raw_messages(path: str | Path, topics: Iterable[str] | None = None) -> Iterator[tuple]:
    """(schema, channel, message) over all files, each file in log time order."""
    from mcap.exceptions import McapError

    wanted = set(topics) if topics is not None else None
    for file in mcap_files(path):
        with open(file, "rb") as stream:
            complete = is_complete(file)
            try:
                # An unfinished file is read in write order (= receive order): sorting would
                # hold every message back until the end, which a truncated file never reaches.
                yield from _reader(stream, complete).iter_messages(
                    topics=list(wanted) if wanted is not None else None,
                    log_time_order=complete,
                )
            except (McapError, EOFError, ValueError, OSError) as err:
                print(f"heli mcap: {file}: stopped reading at a damaged or truncated record "
                      f"({type(err).__name__}: {err})", file=sys.stderr)


class _Decoders:
    def __init__(self) -> None:
        from mcap_ros2.decoder import DecoderFactory

        self._factory = DecoderFactory()
        self._cache: dict[int, Any] = {}

    def decode(self, schema: Any, channel: Any, message: Any) -> Any:
        if schema is None or channel.message_encoding != "cdr":
            raise McapToolError(
                f"{channel.topic}: message encoding {channel.message_encoding!r} without a ros2 "
                "schema; only cdr with ros2msg schemas is decoded"
            )
        dec = self._cache.get(schema.id)
        if dec is None:
            dec = self._factory.decoder_for("cdr", schema)
            if dec is None:
                raise McapToolError(f"{channel.topic}: schema encoding {schema.encoding!r}")
            self._cache[schema.id] = dec
        return dec(message.data)


def iter_messages(
    path: str | Path, topics: Iterable[str] | None = None
) -> Iterator[tuple[str, str, int, int, Any]]:
    """``(topic, type, log_ns, publish_ns, decoded message)`` for every message (log order)."""
    decoders = _Decoders()
    for schema, channel, message in _raw_messages(path, topics):
        type_name = schema.name if schema is not None else ""
        yield (
            channel.topic, type_name, message.log_time, message.publish_time,
            decoders.decode(schema, channel, message),
        )


def _stamp_ns(stamp: Any) -> int:
    return int(stamp.sec) * _NS + int(stamp.nanosec)


def read_topic(path: str | Path, topic: str, names: Sequence[str] | None = None) -> dict:
    """A JointState topic as arrays: ``stamp_ns`` (M,), ``log_ns`` (M,), ``values`` (M, n),
    ``names`` (n,). ``names`` (if given) must match every message's name list."""
    stamps, logs, rows = [], [], []
    seen_names: list[str] | None = list(names) if names is not None else None
    for _, type_name, log_ns, _, msg in iter_messages(path, [topic]):
        if type_name != tp.JOINT_STATE:
            raise McapToolError(f"{topic} is {type_name}, not {tp.JOINT_STATE}")
        got = list(msg.name)
        if seen_names is None:
            seen_names = got
        elif got != seen_names:
            raise McapToolError(
                f"{topic}: message {len(rows)} has names {got[:5]}...; expected {seen_names[:5]}..."
            )
        stamps.append(_stamp_ns(msg.header.stamp))
        logs.append(log_ns)
        rows.append(np.asarray(msg.position, dtype=float))
    n = len(seen_names or ())
    values = np.vstack(rows) if rows else np.zeros((0, n))
    return {
        "stamp_ns": np.asarray(stamps, dtype=np.int64),
        "log_ns": np.asarray(logs, dtype=np.int64),
        "values": values,
        "names": np.asarray(seen_names or [], dtype=str),
    }


def read_run(path: str | Path) -> dict[str, np.ndarray]:
    """The run's vectors on its tick grid; see the module docstring for the keys."""
    per: dict[str, dict] = {}
    for key, (topic, names) in RUN_KEYS.items():
        per[key] = read_topic(path, topic, names)
    grid = np.unique(np.concatenate([p["stamp_ns"] for p in per.values()]))
    out: dict[str, np.ndarray] = {
        "t": grid.astype(float) / _NS,
        "stamp_ns": grid,
    }
    for key, (_, names) in RUN_KEYS.items():
        arr = np.full((grid.size, len(names)), np.nan)
        stamps = per[key]["stamp_ns"]
        if stamps.size:
            # the first message of each stamp: a repeated stamp keeps the earliest received
            uniq, first = np.unique(stamps, return_index=True)
            arr[np.searchsorted(grid, uniq)] = per[key]["values"][first]
        out[key] = arr
        out[f"{key}_count"] = np.asarray(stamps.size)
    return out


def _summary(file: Path) -> Any:
    if not is_complete(file):
        return None
    with open(file, "rb") as stream:
        try:
            return _reader(stream).get_summary()
        except Exception:  # noqa: BLE001 - a truncated file has no usable summary
            return None


def _header(file: Path) -> tuple[str, str]:
    from mcap.stream_reader import StreamReader

    with open(file, "rb") as stream:
        try:
            for record in StreamReader(stream, skip_magic=False).records:
                return getattr(record, "profile", ""), getattr(record, "library", "")
        except Exception:  # noqa: BLE001
            return "", ""
    return "", ""


def bag_info(path: str | Path) -> dict[str, Any]:
    """Files, size, duration, start/end, and per topic type, count, rate, QoS (``inspect``)."""
    files = mcap_files(path)
    per: dict[str, dict[str, Any]] = {}
    first, last = None, None
    has_summary = True
    for file in files:
        summary = _summary(file)
        if summary is None or summary.statistics is None:
            has_summary = False
        if summary is not None:
            for ch in summary.channels.values():
                schema = summary.schemas.get(ch.schema_id)
                per.setdefault(ch.topic, {
                    "type": schema.name if schema else "", "count": 0,
                    "serialization_format": ch.message_encoding,
                    "qos": ch.metadata.get("offered_qos_profiles", ""),
                    "first_ns": None, "last_ns": None,
                })
    for schema, channel, message in _raw_messages(path):
        entry = per.setdefault(channel.topic, {
            "type": schema.name if schema else "", "count": 0,
            "serialization_format": channel.message_encoding,
            "qos": channel.metadata.get("offered_qos_profiles", ""),
            "first_ns": None, "last_ns": None,
        })
        entry["count"] += 1
        ts = message.log_time
        entry["first_ns"] = ts if entry["first_ns"] is None else min(entry["first_ns"], ts)
        entry["last_ns"] = ts if entry["last_ns"] is None else max(entry["last_ns"], ts)
        first = ts if first is None else min(first, ts)
        last = ts if last is None else max(last, ts)
    topics_out = []
    for name, e in per.items():
        span = (e["last_ns"] - e["first_ns"]) / _NS if e["count"] > 1 else 0.0
        topics_out.append({
            "topic": name, "type": e["type"], "count": e["count"],
            "serialization_format": e["serialization_format"],
            "rate_hz": (e["count"] - 1) / span if span > 0 else 0.0,
            "offered_qos_profiles": e["qos"],
        })
    profile, library = _header(files[0])
    sim = [_stamp_ns(m.clock) for _, _, _, _, m in iter_messages(path, [tp.CLOCK])] \
        if per.get(tp.CLOCK, {}).get("count") else []
    return {
        "files": [str(f) for f in files],
        "size_bytes": sum(f.stat().st_size for f in files),
        "profile": profile,
        "library": library,
        "has_summary": has_summary,
        "message_count": sum(t["count"] for t in topics_out),
        "start_ns": first or 0,
        "end_ns": last or 0,
        "duration_s": ((last - first) / _NS) if first is not None else 0.0,
        "sim_start_s": min(sim) / _NS if sim else None,
        "sim_end_s": max(sim) / _NS if sim else None,
        "topics": topics_out,
    }


def _size(n: int) -> str:
    for unit in ("B", "KiB", "MiB", "GiB"):
        if n < 1024 or unit == "GiB":
            return f"{n:.1f} {unit}" if unit != "B" else f"{n} B"
        n /= 1024
    return f"{n} B"


def format_info(info: dict[str, Any]) -> str:
    """``ros2 bag info``-like text of :func:`bag_info`."""
    def stamp(ns: int) -> str:
        return time.strftime("%b %d %Y %H:%M:%S", time.gmtime(ns / _NS)) + f".{ns % _NS:09d} UTC"

    lines = [
        f"Files:             {', '.join(Path(f).name for f in info['files'])}",
        f"Bag size:          {_size(info['size_bytes'])}",
        f"Storage id:        mcap (profile {info['profile'] or '?'}, {info['library'] or '?'})",
        f"Duration:          {info['duration_s']:.3f}s",
        f"Start:             {stamp(info['start_ns'])} ({info['start_ns']})",
        f"End:               {stamp(info['end_ns'])} ({info['end_ns']})",
        f"Messages:          {info['message_count']}",
    ]
    if info.get("sim_end_s") is not None:
        lines.append(f"Simulated time:    {info['sim_start_s']:.6f} s .. {info['sim_end_s']:.6f} s "
                     "(/clock)")
    if not info["has_summary"]:
        lines.append("Summary:           no summary (writer did not close the file); read linearly")
    width = max((len(t["topic"]) for t in info["topics"]), default=0)
    twidth = max((len(t["type"]) for t in info["topics"]), default=0)
    for i, t in enumerate(info["topics"]):
        head = "Topic information: " if i == 0 else " " * 19
        lines.append(
            f"{head}Topic: {t['topic']:<{width}} | Type: {t['type']:<{twidth}} | "
            f"Count: {t['count']} | Serialization Format: {t['serialization_format']} | "
            f"Rate: {t['rate_hz']:.2f} Hz"
        )
    return "\n".join(lines)


# --------------------------------------------------------------------------- export


def _flatten(prefix: str, value: Any, out: dict[str, Any]) -> None:
    """Nested message fields -> dotted column names (sequences of scalars joined by ';')."""
    if hasattr(value, "__slots__") or hasattr(value, "__dict__") and not isinstance(value, type):
        fields = getattr(value, "__slots__", None) or list(vars(value))
        for f in fields:
            name = f.lstrip("_")
            _flatten(f"{prefix}.{name}" if prefix else name, getattr(value, f), out)
    elif isinstance(value, (list, tuple, np.ndarray)) and not isinstance(value, (str, bytes)):
        out[prefix] = ";".join(str(v) for v in value)
    else:
        out[prefix] = value


def _csv_name(topic: str) -> str:
    return (topic.strip("/").replace("/", "_") or "root") + ".csv"


def export_csv(path: str | Path, out_dir: str | Path) -> list[Path]:
    """One CSV per topic in ``out_dir``; returns the files written.

    JointState: ``log_time_ns, stamp_ns, t`` then one column per entry name. Clock:
    ``log_time_ns, clock_ns, t``. DiagnosticArray: ``log_time_ns, stamp_ns, t`` then
    ``<status>/level``, ``<status>/message`` and ``<status>/<key>`` columns (union over the run).
    Other types: dotted field names.
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    rows: dict[str, list[dict[str, Any]]] = {}
    columns: dict[str, list[str]] = {}
    for topic, type_name, log_ns, _, msg in iter_messages(path):
        row: dict[str, Any] = {"log_time_ns": log_ns}
        if type_name == tp.JOINT_STATE:
            ns = _stamp_ns(msg.header.stamp)
            row.update({"stamp_ns": ns, "t": repr(ns / _NS)})
            for name, value in zip(msg.name, msg.position):
                row[name] = repr(float(value))
        elif type_name == tp.CLOCK_TYPE:
            ns = _stamp_ns(msg.clock)
            row.update({"clock_ns": ns, "t": repr(ns / _NS)})
        elif type_name == tp.DIAGNOSTIC_ARRAY:
            ns = _stamp_ns(msg.header.stamp)
            row.update({"stamp_ns": ns, "t": repr(ns / _NS)})
            for status in msg.status:
                level = status.level
                row[f"{status.name}/level"] = level[0] if isinstance(level, bytes) else int(level)
                row[f"{status.name}/message"] = status.message
                for kv in status.values:
                    row[f"{status.name}/{kv.key}"] = kv.value
        else:
            _flatten("", msg, row)
        rows.setdefault(topic, []).append(row)
        cols = columns.setdefault(topic, [])
        for key in row:
            if key not in cols:
                cols.append(key)
    written = []
    for topic, topic_rows in rows.items():
        file = out / _csv_name(topic)
        with open(file, "w", newline="") as fh:
            writer = csv.DictWriter(fh, fieldnames=columns[topic], restval="")
            writer.writeheader()
            writer.writerows(topic_rows)
        written.append(file)
    return written


# --------------------------------------------------------------------------- replay


def _sim_time(msg: Any) -> int | None:
    header = getattr(msg, "header", None)
    if header is not None and hasattr(header, "stamp"):
        return _stamp_ns(header.stamp)
    clock = getattr(msg, "clock", None)
    if clock is not None and hasattr(clock, "sec"):
        return _stamp_ns(clock)
    return None


def _qos_from_metadata(text: str, topic: str) -> Any:
    from heli_msgs_py import qos

    try:
        profiles = yaml.safe_load(text) if text else None
        p = profiles[0]
        return qos.QosSpec(
            history=str(p.get("history", "keep_last")), depth=int(p.get("depth", 10)) or 10,
            reliability=str(p.get("reliability", "reliable")),
            durability=str(p.get("durability", "volatile")),
        ).to_rclpy()
    except Exception:  # noqa: BLE001 - unknown or numeric (v8) profile: use the table's
        return qos.spec_for(topic).to_rclpy()


def replay(
    path: str | Path,
    rate: float = 1.0,
    timeline: str = "sim",
    topics: Sequence[str] | None = None,
    delay: float = 0.5,
    publish_clock: bool = True,
    ros_args: Sequence[str] = (),
    wait_subscribers: int = 0,
) -> int:
    """Republish a recording's bytes; returns the number of messages published.

    ``timeline="sim"``: message i is due when the simulated time (the largest header/clock stamp
    so far) has advanced by ``dt`` since the first, after ``dt / rate`` wall seconds; recorded
    order is kept. ``timeline="log"``: due after (log time - first log time) / rate, like
    ``ros2 bag play``. If the recording has no ``/clock`` and ``publish_clock``, /clock is
    published from the simulated time whenever it advances.

    Start: after ``delay`` s, and (if ``wait_subscribers`` > 0) once every publisher has that
    many subscriptions (at most 15 s, then a warning). End: waits (at most 5 s) until reliable
    subscribers acknowledged everything.
    """
    import rclpy
    from rclpy.duration import Duration
    from rclpy.executors import SingleThreadedExecutor

    if not rate > 0:
        raise McapToolError(f"--rate {rate}: must be > 0")
    if timeline not in ("sim", "log"):
        raise McapToolError(f"--timeline {timeline!r}: use sim or log")
    raw = list(_raw_messages(path, topics))
    if topics is not None:
        missing = set(topics) - {c.topic for _, c, _ in raw}
        if missing:
            raise McapToolError(f"topics not in the recording: {', '.join(sorted(missing))}")
    decoders = _Decoders()
    rclpy.init(args=["heli_mcap_replay", "--ros-args", *ros_args] if ros_args else None)
    node = rclpy.create_node("heli_mcap_replay")
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    publishers: dict[int, Any] = {}
    sent = 0
    try:
        for schema, channel, _ in raw:
            if channel.id not in publishers:
                cls = tp.msg_class(schema.name)
                publishers[channel.id] = node.create_publisher(
                    cls, channel.topic,
                    _qos_from_metadata(channel.metadata.get("offered_qos_profiles", ""),
                                       channel.topic),
                )
        has_clock = any(c.topic == tp.CLOCK for _, c, _ in raw)
        clock_pub = None
        if publish_clock and not has_clock:
            from rosgraph_msgs.msg import Clock

            from heli_msgs_py import qos

            clock_pub = node.create_publisher(Clock, tp.CLOCK, qos.CLOCK_QOS.to_rclpy())
        all_pubs = [*publishers.values(), *([clock_pub] if clock_pub is not None else [])]
        end = time.monotonic() + delay
        give_up = end + 15.0
        while time.monotonic() < end or (
            wait_subscribers > 0
            and any(p.get_subscription_count() < wait_subscribers for p in all_pubs)
        ):
            if time.monotonic() > give_up:
                print(f"heli mcap replay: not every topic has {wait_subscribers} subscribers "
                      "after 15 s; replaying anyway", file=sys.stderr)
                break
            executor.spin_once(timeout_sec=0.02)
        start_wall = time.monotonic()
        sim0 = log0 = None
        sim_now = None
        for schema, channel, message in raw:
            if timeline == "log":
                log0 = message.log_time if log0 is None else log0
                due = (message.log_time - log0) / _NS / rate
            else:
                st = _sim_time(decoders.decode(schema, channel, message))
                if st is not None and (sim_now is None or st > sim_now):
                    sim_now = st
                    if clock_pub is not None:
                        from builtin_interfaces.msg import Time
                        from rosgraph_msgs.msg import Clock

                        clock_pub.publish(Clock(clock=Time(sec=st // _NS, nanosec=st % _NS)))
                sim0 = sim_now if sim0 is None else sim0
                due = ((sim_now - sim0) / _NS / rate) if sim_now is not None else 0.0
            wait = start_wall + due - time.monotonic()
            if wait > 0:
                time.sleep(wait)
            publishers[channel.id].publish(bytes(message.data))
            sent += 1
        # Let reliable writers deliver the tail before the node goes away.
        end = time.monotonic() + 5.0
        for p in all_pubs:
            p.wait_for_all_acked(Duration(seconds=max(0.0, end - time.monotonic())))
    finally:
        executor.shutdown()
        node.destroy_node()
        rclpy.try_shutdown()
    return sent


# --------------------------------------------------------------------------- plot


def _custom_data(path: str | Path) -> dict[str, str]:
    p = Path(path)
    meta = p / "metadata.yaml" if p.is_dir() else p.parent / "metadata.yaml"
    try:
        info = yaml.safe_load(meta.read_text())["rosbag2_bagfile_information"]
        return {str(k): str(v) for k, v in (info.get("custom_data") or {}).items()}
    except (OSError, yaml.YAMLError, KeyError, TypeError, AttributeError):
        return {}


def plot(path: str | Path, out_dir: str | Path, scenario: str | None = None) -> list[Path]:
    """Read the run and call ``heli_mpc_node.plots.plot_run(data, scenario, out_dir)``.

    ``scenario``: a name or YAML path for ``heli_mpc_node.scenario.load_scenario``; default the
    recording's ``custom_data`` key ``scenario`` (recorder ``--custom scenario=...``); an error
    naming the fix when neither is there.
    """
    try:
        from heli_mpc_node.plots import plot_run
    except ImportError as err:
        raise McapToolError(
            f"plotting needs heli_mpc_node.plots.plot_run, which is not available ({err}); "
            "use `heli mcap export` for CSV meanwhile"
        ) from None
    data = read_run(path)
    if data["t"].size == 0:
        raise McapToolError(f"{path}: no state, measurement, reference or command messages")
    name = scenario or _custom_data(path).get("scenario")
    if not name:
        raise McapToolError(
            f"{path}: which scenario? give --scenario NAME|YAML (the recording's metadata.yaml "
            "has no custom_data 'scenario')"
        )
    from heli_mpc_node.scenario import ScenarioError, load_scenario

    try:
        scen = load_scenario(name)
    except (ScenarioError, OSError) as err:
        raise McapToolError(f"--scenario {name}: {err}") from None
    Path(out_dir).mkdir(parents=True, exist_ok=True)
    return [Path(p) for p in plot_run(data, scen, Path(out_dir))]


# --------------------------------------------------------------------------- CLI


def build_parser() -> argparse.ArgumentParser:
    """``heli mcap`` argument parser."""
    parser = argparse.ArgumentParser(prog="heli mcap", description=__doc__.split("\n")[0])
    sub = parser.add_subparsers(dest="action", required=True, metavar="ACTION")
    p = sub.add_parser("inspect", help="topics, types, counts, rates, duration")
    p.add_argument("path")
    p.add_argument("--json", action="store_true")
    p = sub.add_parser("export", help="one CSV per topic")
    p.add_argument("path")
    p.add_argument("--out", required=True)
    p.add_argument("--json", action="store_true")
    p = sub.add_parser("replay", help="republish on simulated time with /clock")
    p.add_argument("path")
    p.add_argument("--rate", type=float, default=1.0, help="speed factor (default 1 = recorded)")
    p.add_argument("--timeline", choices=("sim", "log"), default="sim",
                   help="pace by simulated stamps (default) or by recorded receive times")
    p.add_argument("--topics", nargs="+", default=None)
    p.add_argument("--delay", type=float, default=0.5, help="discovery wait before the first")
    p.add_argument("--no-clock", action="store_true", help="never synthesize /clock")
    p.add_argument("--wait-subscribers", type=int, default=0, metavar="K",
                   help="start once every topic has K subscribers (at most 15 s)")
    p.add_argument("--json", action="store_true")
    p = sub.add_parser("plot", help="the study's figures from a recording")
    p.add_argument("path")
    p.add_argument("--out", required=True)
    p.add_argument("--scenario", default=None)
    p.add_argument("--json", action="store_true")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """``heli mcap ACTION ...``; returns the exit status (2 for a bad recording or argument)."""
    argv = list(sys.argv[1:] if argv is None else argv)
    ros_args: list[str] = []
    if "--ros-args" in argv:
        i = argv.index("--ros-args")
        argv, ros_args = argv[:i], argv[i + 1:]
    args = build_parser().parse_args(argv)
    try:
        if args.action == "inspect":
            info = bag_info(args.path)
            print(json.dumps(info, indent=2) if args.json else format_info(info))
        elif args.action == "export":
            files = export_csv(args.path, args.out)
            if args.json:
                print(json.dumps({"files": [str(f) for f in files]}))
            else:
                for f in files:
                    print(f)
        elif args.action == "replay":
            t0 = time.monotonic()
            n = replay(args.path, rate=args.rate, timeline=args.timeline, topics=args.topics,
                       delay=args.delay, publish_clock=not args.no_clock, ros_args=ros_args,
                       wait_subscribers=args.wait_subscribers)
            wall = time.monotonic() - t0
            if args.json:
                print(json.dumps({"published": n, "wall_s": wall}))
            else:
                print(f"replayed {n} messages in {wall:.2f} s")
        elif args.action == "plot":
            files = plot(args.path, args.out, args.scenario)
            if args.json:
                print(json.dumps({"files": [str(f) for f in files]}))
            else:
                for f in files:
                    print(f)
    except (McapToolError, tp.TopicError) as err:
        print(f"heli mcap {args.action}: {err}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
