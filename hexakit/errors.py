"""The exceptions hexakit raises for bad input.

Every error is a :class:`HexakitError`, so a caller (the CLI in particular) can catch
them all in one place, and each is also a :class:`ValueError`, so ordinary code that
catches bad values keeps working. Messages say what was wrong and what is allowed.
"""

from __future__ import annotations


class HexakitError(Exception):
    """Base class of every error hexakit raises on purpose."""


class GeometryError(HexakitError, ValueError):
    """A robot dimension, mount or joint limit is invalid (names the field and value)."""


class UnreachableError(HexakitError, ValueError):
    """A foot target lies outside a leg's reach (names the point, its distance, the range)."""


class JointLimitError(UnreachableError):
    """A foot target is reachable by the links but only past a joint limit."""


class InputError(HexakitError, ValueError):
    """An array argument has the wrong shape or holds NaN or infinity."""


class ScenarioError(HexakitError, ValueError):
    """A scenario file or setting is invalid: names the file, the key and what is allowed."""


class OutputError(HexakitError, OSError):
    """An output path cannot be written: names the path and why (checked before the work)."""


class BatchError(HexakitError):
    """Runs of a batch failed; the others finished.

    The message names each failed run (its index, scene, controller, time and error).
    ``failures`` maps a failed run's index to its exception; ``logs`` holds every run's
    log in order (a failed run's up to its last complete tick, ``stop_reason = "error"``,
    or None when it failed before its first tick)."""

    def __init__(self, message: str, failures: dict[int, BaseException], logs: list) -> None:  # type: ignore[type-arg]
        super().__init__(message)
        self.failures = failures
        self.logs = logs

    def __reduce__(self) -> tuple[type[BatchError], tuple[str, dict[int, BaseException], list]]:  # type: ignore[type-arg]
        """Pickled whole (a process pool sends it back to the caller)."""
        return (BatchError, (str(self), self.failures, self.logs))
