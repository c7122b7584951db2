"""Exception types raised at the model's API boundaries."""

from __future__ import annotations


class ModelError(Exception):
    """Base class of the helicopter model's errors."""


class ConfigError(ModelError, ValueError):
    """A helicopter configuration is invalid; the message names the key and the fix."""


class TrimError(ModelError):
    """A flight condition could not be trimmed; the message says which and why."""


class LinearizationError(ModelError):
    """A linearisation failed its accuracy check."""
