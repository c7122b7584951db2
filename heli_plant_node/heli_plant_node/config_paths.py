"""Where the stack's YAML lives: helicopter data, scenarios, node parameters, the paper's numbers.

One resolver for every package, in this order:
1. ``$HELI_CONFIG_DIR`` (a directory laid out like the repository's ``config/``);
2. the checkout's ``config/`` (editable installs, the default for ``make demo`` and the tests);
3. the installed copy: ``<prefix>/share/heli_mpc_stack/config`` (pip, non-editable) or
   ``<prefix>/share/heli_plant_node/config`` for each prefix on ``AMENT_PREFIX_PATH`` (colcon).
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

#: Sub-directories of the config tree.
SUBDIRS = ("helicopter", "scenarios", "nodes", "paper")


class ConfigDirError(FileNotFoundError):
    """No config directory could be found."""


def _candidates() -> list[Path]:
    out: list[Path] = []
    env = os.environ.get("HELI_CONFIG_DIR")
    if env:
        out.append(Path(env))
    out.append(Path(__file__).resolve().parents[2] / "config")
    out.append(Path(sys.prefix) / "share" / "heli_mpc_stack" / "config")
    for prefix in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep):
        if prefix:
            out.append(Path(prefix) / "share" / "heli_plant_node" / "config")
    return out


def config_dir(sub: str | None = None) -> Path:
    """The config directory (or its ``sub`` directory: helicopter, scenarios, nodes, paper)."""
    if sub is not None and sub not in SUBDIRS:
        raise ValueError(f"config_dir: unknown sub-directory {sub!r}; choose from {SUBDIRS}")
    tried = _candidates()
    for base in tried:
        path = base / sub if sub else base
        if path.is_dir():
            return path
    raise ConfigDirError(
        f"no config directory{' ' + sub if sub else ''} found (tried "
        + ", ".join(str(p) for p in tried)
        + "); set HELI_CONFIG_DIR to a directory laid out like the repository's config/"
    )
