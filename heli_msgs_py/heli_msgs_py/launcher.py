"""Run a scenario through the ROS 2 node stack: ``heli launch SCENARIO --out DIR``.

    heli launch SCENARIO.yaml --out DIR [--lockstep [--max-speed X] | --rate R] [--duration S]
                [--seed N] [--params-file FILE] [--domain-id N] [--no-record] [--no-plots]
                [--overwrite] [--json]
    python -m heli_msgs_py.launcher ...   (or this file as a script: the same)

What it does (the ROS ``launch`` package is not on PyPI, so this is our own, small launcher):

1. Loads and validates the scenario (a malformed file stops here, naming the bad key).
2. Writes one ROS parameter file per node into ``DIR/params/`` -- the defaults of
   ``config/nodes/*.yaml`` (found by ``heli_plant_node.config_paths``; node-name blocks with
   ``ros__parameters``) plus what this run decides (scenario path, mode, rate, duration, the
   start-up gating); ``--params-file`` files follow it on each node's command line, so they
   override it, as with ``ros2 run``.
3. Picks a fresh ``ROS_DOMAIN_ID`` and loopback-only discovery (``ros_env.loopback_env``) for
   every child, so parallel runs never see each other and nothing leaves 127.0.0.1.
4. Starts the recorder (``DIR/bag``, a rosbag2 MCAP directory) and waits for its ``READY``, then
   the MPC, reference and plant nodes, each its own process with
   ``--ros-args --params-file ...``; their output goes to ``DIR/logs/<node>.log``. Children run in
   their own session: a Ctrl-C reaches only the launcher, which then stops them in order.
5. Waits for the scenario's end: the plant node exits 0 after its last tick.
6. Stops the other nodes (SIGINT, then SIGTERM, then SIGKILL if they hang), and the recorder
   last, so it closes a complete, readable file.
7. Reads the recording back, prints a summary, writes ``DIR/summary.json`` and the plots.

Failures: a node that exits before the scenario's end is named (with its exit status and the tail
of its log); the rest are stopped, the recording is kept, the exit status is 1 (2 when a node
refused to start because of its configuration). A recording with fewer messages on a per-tick
topic than the plant published (``missing_messages``: a recorder that fell more than the
publishers' history, 2000 ticks, behind) fails the run too (exit status 1, "INCOMPLETE
recording" in the summary). SIGINT or SIGTERM to the launcher stops the stack
the same clean way (exit 130): the recording holds everything published until then.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import math
import os
import signal
import subprocess
import sys
import threading
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO, Any

import yaml

if __package__ in (None, ""):  # run as a script: make the package importable as such
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from heli_msgs_py.ros_env import loopback_env  # noqa: E402
from heli_msgs_py.scenario_io import (  # noqa: E402
    ScenarioLoadError,
    apply_overrides,
    load_checked,
    scenario_dt,
)


def node_config_dir() -> Path | None:
    """config/nodes, found as every config file is (heli_plant_node.config_paths), or None."""
    from heli_plant_node.config_paths import ConfigDirError, config_dir

    try:
        return config_dir("nodes")
    except ConfigDirError:
        return None  # the nodes' built-in defaults apply


EXIT_OK, EXIT_FAILED, EXIT_CONFIG, EXIT_INTERRUPTED = 0, 1, 2, 130


@dataclass(frozen=True)
class NodeSpec:
    """One node process of the stack."""

    name: str  #: ROS node name, the block name in its parameter file
    module: str  #: python -m MODULE
    config: str  #: file in config/nodes
    background: bool = False  #: off the tick's critical path: runs at a lower priority


STACK: tuple[NodeSpec, ...] = (
    NodeSpec("heli_mpc", "heli_mpc_node.node", "mpc.yaml"),
    NodeSpec("heli_reference", "heli_reference_node.node", "reference.yaml", background=True),
    NodeSpec("heli_plant", "heli_plant_node.node", "plant.yaml"),
)
PLANT = "heli_plant"
RECORDER = "heli_recorder"
#: SIGINT grace of a node: longer than its exit flush (node_base.FLUSH_TIMEOUT_S, 10 s), which
#: waits for a lagging recorder to acknowledge everything published.
STOP_GRACE_S = 15.0


class LaunchError(Exception):
    """Bad launcher input (the message says what and how to fix it)."""


@dataclass(frozen=True)
class LaunchOptions:
    """A validated launch request (see the module docstring)."""

    scenario: str
    out: Path
    mode: str = "lockstep"
    rate: float = 1.0
    duration: float = 0.0
    max_speed: float = 0.0  #: lockstep cap, x real time (0 = none)
    seed: int = -1
    params_files: tuple[Path, ...] = ()
    domain_id: int | None = None
    record: bool = True
    plots: bool = True
    overwrite: bool = False
    startup_timeout_s: float = 60.0
    timeout_s: float = 0.0  #: 0 = derived from the duration
    quiet: bool = False
    #: niceness added to the reference node (one tick ahead, off the critical path); 0 by
    #: default: measured without a clear effect here. The recorder always runs at normal
    #: priority (it must not fall behind).
    background_nice: int = 0
    #: the recorder's executor: events (rclpy's EventsExecutor where available) | single
    recorder_executor: str = "events"

    def __post_init__(self) -> None:
        if self.recorder_executor not in ("events", "single"):
            raise LaunchError(
                f"--recorder-executor {self.recorder_executor!r}: use events or single"
            )
        if self.mode not in ("lockstep", "realtime"):
            raise LaunchError(f"mode {self.mode!r}: use lockstep or realtime")
        if not (math.isfinite(self.rate) and self.rate > 0):
            raise LaunchError(f"--rate {self.rate}: must be a number > 0")
        if not (math.isfinite(self.max_speed) and self.max_speed >= 0):
            raise LaunchError(f"--max-speed {self.max_speed}: must be >= 0 (0 = no cap)")
        if not (math.isfinite(self.duration) and self.duration >= 0):
            raise LaunchError(f"--duration {self.duration}: must be >= 0 (0 = the scenario's)")
        for f in self.params_files:
            if not Path(f).is_file():
                raise LaunchError(f"--params-file {f}: no such file")
        if self.domain_id is not None and not 0 <= self.domain_id <= 232:
            raise LaunchError(f"--domain-id {self.domain_id}: must be 0..232")


@dataclass
class LaunchResult:
    """What happened: exit status, the reason, where things are."""

    exit_code: int
    reason: str
    out: Path
    bag: Path | None
    dead_node: str | None = None
    domain_id: int = 0
    exit_codes: dict[str, int | None] = field(default_factory=dict)
    plant_stats: dict[str, Any] = field(default_factory=dict)
    summary: dict[str, Any] = field(default_factory=dict)
    plots: list[str] = field(default_factory=list)


@dataclass
class Child:
    """A started child process and its log."""

    name: str
    argv: list[str]
    log_path: Path
    proc: subprocess.Popen
    log: IO[str]
    reader: threading.Thread | None = None
    lines: list[str] = field(default_factory=list)

    def tail(self, n: int = 12) -> str:
        """The last lines of the child's log."""
        with contextlib.suppress(OSError):
            self.log.flush()
            text = self.log_path.read_text(errors="replace").splitlines()
            return "\n".join("    " + line for line in text[-n:])
        return ""


def describe_exit(code: int | None) -> str:
    """An exit status as words: 'exit code 3', 'killed by SIGKILL'."""
    if code is None:
        return "still running"
    if code < 0:
        try:
            return f"killed by {signal.Signals(-code).name}"
        except ValueError:
            return f"killed by signal {-code}"
    return f"exit code {code}"


def node_params(spec: NodeSpec, overrides: dict[str, Any]) -> dict[str, Any]:
    """The node's parameter file content: config/nodes defaults updated with ``overrides``."""
    base: dict[str, Any] = {}
    where = node_config_dir()
    path = where / spec.config if where is not None else None
    if path is not None and path.is_file():
        try:
            base = yaml.safe_load(path.read_text()) or {}
        except yaml.YAMLError as exc:
            raise LaunchError(f"{path}: not valid YAML: {exc}") from None
    block = base.setdefault(spec.name, {}).setdefault("ros__parameters", {})
    block.update(overrides)
    return base


def _log(opts: LaunchOptions, text: str) -> None:
    if not opts.quiet:
        print(f"[launch] {text}", flush=True)


class Launch:
    """One run of the stack (see module docstring); :meth:`run` does it all."""

    def __init__(self, opts: LaunchOptions) -> None:
        self.opts = opts
        self.children: dict[str, Child] = {}
        self.signalled: str | None = None
        self.recorder_closed = ""
        self.scenario_arg = opts.scenario

    # -- preparation -------------------------------------------------------------------------
    def prepare(self) -> tuple[Any, dict[str, Path]]:
        """Validate the scenario, create the output tree, write the parameter files (sets
        ``self.scenario_arg``: the scenario name, or the file's absolute path)."""
        opts = self.opts
        try:
            scenario = apply_overrides(load_checked(opts.scenario), opts.duration, opts.seed)
        except ScenarioLoadError as exc:
            raise LaunchError(str(exc)) from None
        scenario_arg = opts.scenario
        if Path(opts.scenario).is_file():
            scenario_arg = str(Path(opts.scenario).resolve())
        self.scenario_arg = scenario_arg
        out = opts.out
        bag = out / "bag"
        if bag.exists():
            if not opts.overwrite:
                raise LaunchError(
                    f"{bag} exists; choose another --out or pass --overwrite to replace the run"
                )
            import shutil

            for sub in ("bag", "logs", "params", "plots"):
                shutil.rmtree(out / sub, ignore_errors=True)
            for f in ("summary.json", "plant_stats.json", "launch.json"):
                (out / f).unlink(missing_ok=True)
        try:
            for sub in ("params", "logs"):
                (out / sub).mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise LaunchError(f"--out {out}: cannot create the run directory: {exc}") from None
        rec = opts.record
        common = {"scenario": scenario_arg, "wait_for_peers": True, "recording": rec}
        per_node = {
            "heli_plant": {
                **common,
                "mode": opts.mode,
                "rate": float(opts.rate),
                "duration": float(opts.duration),
                "max_speed": float(opts.max_speed),
                "seed": int(opts.seed),
                "startup_timeout_s": float(opts.startup_timeout_s),
                "stats_file": str((out / "plant_stats.json").resolve()),
            },
            "heli_reference": {**common, "duration": float(opts.duration)},
            "heli_mpc": dict(common),
        }
        files = {}
        for spec in STACK:
            path = out / "params" / f"{spec.name}.yaml"
            path.write_text(
                "# Written by heli launch for this run: config/nodes defaults + run settings.\n"
                + yaml.safe_dump(node_params(spec, per_node[spec.name]), sort_keys=False)
            )
            files[spec.name] = path
        return scenario, files

    # -- processes ---------------------------------------------------------------------------
    def _spawn(
        self,
        name: str,
        argv: list[str],
        env: dict[str, str],
        capture_stdout: bool = False,
        nice: int = 0,
    ) -> Child:
        log_path = self.opts.out / "logs" / f"{name}.log"
        log = open(log_path, "w", buffering=1)  # noqa: SIM115 - closed in _close_logs
        log.write("$ " + " ".join(argv) + "\n")
        proc = subprocess.Popen(
            argv,
            env=env,
            stdin=subprocess.DEVNULL,
            stdout=subprocess.PIPE if capture_stdout else log,
            stderr=log,
            text=True,
            start_new_session=True,
        )
        if nice:  # lowering a child's priority needs no privileges
            with contextlib.suppress(OSError):
                os.setpriority(
                    os.PRIO_PROCESS, proc.pid, os.getpriority(os.PRIO_PROCESS, proc.pid) + nice
                )
        child = Child(name, argv, log_path, proc, log)
        if capture_stdout:

            def pump() -> None:
                assert proc.stdout is not None
                for line in proc.stdout:
                    child.lines.append(line.rstrip("\n"))
                    log.write(line)

            child.reader = threading.Thread(target=pump, daemon=True)
            child.reader.start()
        self.children[name] = child
        return child

    def _start_recorder(self, env: dict[str, str], scenario_arg: str) -> Child:
        from heli_msgs_py.recorder import recorder_command

        # custom_data scenario=...: `heli mcap plot DIR` finds the scenario without --scenario
        extra = ["--custom", f"scenario={scenario_arg}"]
        extra += ["--executor", self.opts.recorder_executor]
        child = self._spawn(
            RECORDER, recorder_command(self.opts.out / "bag", extra=extra), env,
            capture_stdout=True,
        )
        deadline = time.monotonic() + self.opts.startup_timeout_s
        while time.monotonic() < deadline:
            if any(line.startswith("READY") for line in child.lines):
                return child
            if child.proc.poll() is not None:
                raise LaunchError(
                    f"the recorder exited at start-up ({describe_exit(child.proc.returncode)}):"
                    f"\n{child.tail()}"
                )
            if self.signalled:
                return child
            time.sleep(0.02)
        raise LaunchError(f"the recorder did not get ready within {self.opts.startup_timeout_s} s")

    def _stop(self, names: Sequence[str], grace_s: float = STOP_GRACE_S) -> None:
        """SIGINT, then SIGTERM, then SIGKILL; each stage waits ``grace_s`` at most."""
        live = [self.children[n] for n in names if n in self.children]
        for sig, wait in ((signal.SIGINT, grace_s), (signal.SIGTERM, 3.0), (signal.SIGKILL, 3.0)):
            live = [c for c in live if c.proc.poll() is None]
            if not live:
                return
            for c in live:
                with contextlib.suppress(ProcessLookupError):
                    c.proc.send_signal(sig)
            deadline = time.monotonic() + wait
            for c in live:
                with contextlib.suppress(subprocess.TimeoutExpired):
                    c.proc.wait(timeout=max(0.0, deadline - time.monotonic()))
            if sig != signal.SIGKILL:
                for c in live:
                    if c.proc.poll() is None:
                        _log(self.opts, f"{c.name} ignored {sig.name}; escalating")

    def _close_logs(self) -> None:
        for c in self.children.values():
            if c.reader is not None:
                c.reader.join(timeout=5)
            with contextlib.suppress(OSError):
                c.log.close()

    # -- the run -----------------------------------------------------------------------------
    def run(self) -> LaunchResult:
        """Start, supervise and stop the stack; read back and summarise the recording."""
        opts = self.opts
        scenario, files = self.prepare()
        env = loopback_env(opts.domain_id)
        domain = int(env["ROS_DOMAIN_ID"])
        dt = scenario_dt(scenario)
        duration = float(scenario.duration)
        ticks = int(round(duration / dt))
        timeout = opts.timeout_s or (
            opts.startup_timeout_s
            + 60.0
            + (duration / opts.rate * 1.5 if opts.mode == "realtime" else duration * 20.0)
        )
        mode = "lockstep" if opts.mode == "lockstep" else f"real time x{opts.rate:g}"
        _log(
            opts,
            f"scenario {opts.scenario} ({ticks} ticks, {duration:g} s simulated), {mode}, "
            f"ROS_DOMAIN_ID={domain}, loopback discovery, output {opts.out}",
        )

        def on_signal(signum: int, _frame: Any) -> None:
            if self.signalled is None:
                self.signalled = signal.Signals(signum).name

        previous = {s: signal.signal(s, on_signal) for s in (signal.SIGINT, signal.SIGTERM)}
        result = LaunchResult(
            EXIT_FAILED, "", opts.out, opts.out / "bag" if opts.record else None, domain_id=domain
        )
        try:
            if opts.record:
                self._start_recorder(env, self.scenario_arg)
            for spec in STACK:
                argv = [
                    sys.executable,
                    "-m",
                    spec.module,
                    "--ros-args",
                    "--params-file",
                    str(files[spec.name].resolve()),
                ]
                for extra in opts.params_files:
                    argv += ["--params-file", str(Path(extra).resolve())]
                self._spawn(
                    spec.name, argv, env, nice=self.opts.background_nice if spec.background else 0
                )
            _log(
                opts,
                "started " + ", ".join(f"{n} (pid {c.proc.pid})" for n, c in self.children.items()),
            )
            result.exit_code, result.reason, result.dead_node = self._supervise(timeout)
        except LaunchError as exc:
            result.exit_code, result.reason = EXIT_FAILED, str(exc)
        finally:
            with contextlib.suppress(Exception):
                self._stop([s.name for s in STACK])
            if opts.record and RECORDER in self.children:
                self._stop([RECORDER], grace_s=20.0)
            self._close_logs()
            for s, handler in previous.items():
                signal.signal(s, handler)
        result.exit_codes = {n: c.proc.returncode for n, c in self.children.items()}
        rec = self.children.get(RECORDER)
        if rec is not None:
            closed = [line for line in rec.lines if line.startswith("CLOSED")]
            self.recorder_closed = closed[-1] if closed else ""
            if not closed:
                result.reason += (
                    f"; the recorder did not report closing its file "
                    f"({describe_exit(rec.proc.returncode)})"
                )
        stats_path = opts.out / "plant_stats.json"
        if stats_path.is_file():
            with contextlib.suppress(ValueError):
                result.plant_stats = json.loads(stats_path.read_text())
        self._finish(result, scenario)
        return result

    def _supervise(self, timeout: float) -> tuple[int, str, str | None]:
        """Wait for the plant to finish, a child to die, a signal or the timeout."""
        start = time.monotonic()
        while True:
            if self.signalled:
                return EXIT_INTERRUPTED, f"interrupted by {self.signalled}", None
            for name, c in self.children.items():
                code = c.proc.poll()
                if code is None:
                    continue
                if name == PLANT and code == 0:
                    return EXIT_OK, "scenario complete", None
                # anything else that ends is a failure, named
                early = time.monotonic() - start < 15.0 and code == 2
                what = "refused to start" if early else "died"
                reason = (
                    f"node {name} {what} ({describe_exit(code)}); stopped the rest\n"
                    f"  last lines of {c.log_path}:\n{c.tail()}"
                )
                return (EXIT_CONFIG if early else EXIT_FAILED), reason, name
            if time.monotonic() - start > timeout:
                why = f"timeout: the scenario did not end within {timeout:.0f} s"
                return EXIT_FAILED, why, None
            time.sleep(0.05)

    # -- afterwards --------------------------------------------------------------------------
    def _finish(self, result: LaunchResult, scenario: Any) -> None:
        opts = self.opts
        bag = result.bag
        data = None
        if bag is not None and (bag / "metadata.yaml").is_file():
            try:
                result.summary, data = read_back(bag)
            except Exception as exc:  # a broken recording is reported, not hidden
                result.summary = {"error": f"cannot read the recording back: {exc}"}
        missing = missing_messages(result.summary.get("topics", {}), result.plant_stats, opts.mode)
        if missing:
            result.summary["missing"] = missing
            text = ", ".join(f"{t} {n}" for t, n in missing.items())
            result.summary["error"] = f"INCOMPLETE recording: messages missing: {text}"
            if result.exit_code == EXIT_OK:
                result.exit_code = EXIT_FAILED
                result.reason = f"the recording lost messages ({text})"
        if opts.plots and data is not None and len(data.get("t", ())) > 1:
            try:
                from heli_mpc_node.plots import plot_run

                result.plots = [str(p) for p in plot_run(data, scenario, opts.out / "plots")]
            except Exception as exc:
                result.summary["plot_error"] = f"{type(exc).__name__}: {exc}"
        record = {
            "exit_code": result.exit_code,
            "reason": result.reason,
            "dead_node": result.dead_node,
            "domain_id": result.domain_id,
            "exit_codes": result.exit_codes,
            "recorder": self.recorder_closed,
            "plant": result.plant_stats,
            "recording": result.summary,
            "plots": result.plots,
        }
        (opts.out / "summary.json").write_text(json.dumps(record, indent=2, default=str) + "\n")


def missing_messages(
    counts: dict[str, int], plant_stats: dict[str, Any], mode: str
) -> dict[str, int]:
    """Per-tick topics with fewer recorded messages than the plant published (topic -> how many
    are missing); {} when complete or when there is nothing to compare with.

    The plant publishes /clock, /heli/state and /heli/measurement once per started tick; in
    lockstep every tick the plant advanced had its command and its reference (the MPC answers
    only with a reference in hand). In real time late commands are not counted here."""
    published = plant_stats.get("measurements_published")
    if not counts or not published:
        return {}
    expected = {"/clock": published, "/heli/state": published, "/heli/measurement": published}
    if mode == "lockstep":
        ticks = int(plant_stats.get("ticks") or 0)
        expected |= {"/heli/command": ticks, "/heli/reference": ticks}
    return {
        t: int(n) - int(counts.get(t, 0))
        for t, n in expected.items()
        if int(counts.get(t, 0)) < int(n)
    }


def read_back(bag: Path) -> tuple[dict[str, Any], dict[str, Any] | None]:
    """Summary of a recording and its per-tick arrays (via ROSMSG's ``mcap_tools.read_run``)."""
    meta = yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    counts = {
        t["topic_metadata"]["name"]: int(t["message_count"])
        for t in meta.get("topics_with_message_count", [])
    }
    summary: dict[str, Any] = {
        "bag": str(bag),
        "messages": int(meta.get("message_count", 0)),
        "topics": counts,
    }
    try:
        from heli_msgs_py.mcap_tools import read_run
    except ImportError:
        return summary, None
    run = read_run(bag)
    data = (
        {
            k: getattr(run, k)
            for k in ("t", "state", "measurement", "command", "reference")
            if hasattr(run, k)
        }
        if not isinstance(run, dict)
        else run
    )
    summary["ticks"] = int(len(data.get("t", ())))
    return summary, data


def format_summary(result: LaunchResult) -> str:
    """The human-readable end-of-run report."""
    lines = [f"result: {'OK' if result.exit_code == 0 else 'FAILED'} -- {result.reason}"]
    s = result.plant_stats
    if s and not s.get("ticks"):
        lines.append("plant: did not tick")
    elif s:
        from heli_plant_node.node import format_stats

        lines.append("plant: " + format_stats(s))
    rec = result.summary
    if rec.get("topics"):
        lines.append(f"recording {rec['bag']}: {rec['messages']} messages")
        for topic, n in sorted(rec["topics"].items()):
            lines.append(f"  {topic:<22} {n:>7}")
    if rec.get("error"):
        lines.append(rec["error"])
    for key, value in rec.items():
        if key not in ("bag", "messages", "topics", "error", "missing"):
            lines.append(f"  {key}: {value}")
    if result.plots:
        lines.append("plots: " + ", ".join(result.plots))
    return "\n".join(lines)


def build_parser() -> argparse.ArgumentParser:
    """``heli launch`` arguments."""
    p = argparse.ArgumentParser(
        prog="heli launch",
        description="Run a scenario through the ROS 2 node stack (plant, reference, MPC, "
        "recorder), record it to MCAP, summarise and plot it.",
    )
    p.add_argument("scenario", help="scenario YAML file or name (e.g. example1)")
    p.add_argument("--out", required=True, type=Path, help="output directory of the run")
    mode = p.add_mutually_exclusive_group()
    mode.add_argument(
        "--lockstep",
        action="store_true",
        help="each tick waits for its command (deterministic; the default)",
    )
    mode.add_argument(
        "--rate",
        type=float,
        default=None,
        help="real time scaled by R (27 Hz x R ticks), late commands are missed",
    )
    p.add_argument(
        "--duration", type=float, default=0.0, help="simulated seconds (default: the scenario's)"
    )
    p.add_argument(
        "--max-speed",
        type=float,
        default=0.0,
        help="lockstep: at most this many times real time (default: as fast as it goes)",
    )
    p.add_argument("--seed", type=int, default=-1, help="noise seed (default: the scenario's)")
    p.add_argument(
        "--params-file",
        action="append",
        default=[],
        type=Path,
        help="extra ROS parameter file for every node (node-name blocks); repeatable",
    )
    p.add_argument(
        "--domain-id", type=int, default=None, help="ROS_DOMAIN_ID (default: a fresh one per run)"
    )
    p.add_argument("--no-record", action="store_true", help="run without the recorder")
    p.add_argument("--no-plots", action="store_true", help="do not write the plots")
    p.add_argument("--overwrite", action="store_true", help="replace an earlier run in --out")
    p.add_argument(
        "--startup-timeout",
        type=float,
        default=60.0,
        help="seconds for the nodes to find each other",
    )
    p.add_argument(
        "--timeout",
        type=float,
        default=0.0,
        help="seconds for the whole run (default: from the duration)",
    )
    p.add_argument(
        "--recorder-executor",
        choices=("events", "single"),
        default="events",
        help="the recorder's rclpy executor (default events: EventsExecutor where available)",
    )
    p.add_argument("--json", action="store_true", help="print the summary as JSON")
    return p


def options_from_args(args: argparse.Namespace) -> LaunchOptions:
    """Parsed arguments -> :class:`LaunchOptions` (raises LaunchError)."""
    return LaunchOptions(
        scenario=args.scenario,
        out=args.out,
        mode="realtime" if args.rate is not None else "lockstep",
        rate=float(args.rate) if args.rate is not None else 1.0,
        duration=args.duration,
        max_speed=args.max_speed,
        seed=args.seed,
        params_files=tuple(args.params_file),
        domain_id=args.domain_id,
        record=not args.no_record,
        plots=not args.no_plots,
        overwrite=args.overwrite,
        startup_timeout_s=args.startup_timeout,
        timeout_s=args.timeout,
        quiet=args.json,
        recorder_executor=args.recorder_executor,
    )


def launch(opts: LaunchOptions) -> LaunchResult:
    """Run the stack once (the API behind ``heli launch`` and ``heli demo``)."""
    return Launch(opts).run()


def main(argv: Sequence[str] | None = None) -> int:
    """``heli launch ...``; returns the exit status (see module docstring)."""
    args = build_parser().parse_args(list(sys.argv[1:] if argv is None else argv))
    try:
        opts = options_from_args(args)
        result = launch(opts)
    except LaunchError as exc:
        print(f"heli launch: error: {exc}", file=sys.stderr)
        return EXIT_CONFIG
    if args.json:
        print(
            json.dumps(
                (opts.out / "summary.json").read_text()
                and json.loads((opts.out / "summary.json").read_text()),
                indent=2,
            )
        )
    else:
        print(format_summary(result), flush=True)
    if result.exit_code != 0:
        print(f"heli launch: {result.reason.splitlines()[0]}", file=sys.stderr)
    return result.exit_code


if __name__ == "__main__":
    sys.exit(main())
