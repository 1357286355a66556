"""Reading TOML settings: one reader for scenario files, controller tables and ``--param``.

Every setting hexakit reads from a file or the command line goes through
:class:`TableReader`, so every refusal has the same form: *where* (the file or
``--param``), *which key* (``obstacles[2].radius``), *what is allowed* and *what was
given*. :func:`read_dataclass` fills a frozen dataclass of settings from a table, taking
each field's type from its default, so a dataclass stays the one home of its defaults.

Physical bounds: numbers are finite, and coordinates and sizes stay within stated
ranges (:data:`MAX_COORDINATE_M`, :data:`MAX_SIZE_M`) so that no overflow or absurd run
slips through a check that compares distances.
"""

from __future__ import annotations

import dataclasses
import math
import sys
from collections.abc import Mapping
from typing import Any, TypeVar

from hexakit.errors import HexakitError, InputError, ScenarioError

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib

MAX_COORDINATE_M = 1.0e4
"""The largest |x| or |y| (m) a scenario may use: 10 km, far past any arena."""
MAX_SIZE_M = 1.0e3
"""The largest obstacle size, radius or range (m)."""

T = TypeVar("T")


def load_toml(text: str, source: str, error: type[HexakitError] = ScenarioError) -> dict[str, Any]:
    """Parse TOML ``text``; a syntax error or absurd nesting raises ``error`` naming ``source``."""
    try:
        data: dict[str, Any] = tomllib.loads(text)
        return data
    except tomllib.TOMLDecodeError as exc:
        raise error(f"{source}: not valid TOML: {exc}") from None
    except RecursionError:
        raise error(f"{source}: not valid TOML: arrays or tables nested too deeply") from None


def describe(value: object, limit: int = 60) -> str:
    """``value`` for an error message, cut to ``limit`` characters: as TOML spells it
    for a boolean (``true``, ``false``: the files and ``--param`` are TOML), else its
    ``repr``."""
    text = ("true" if value else "false") if isinstance(value, bool) else repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."


class TableReader:
    """Typed access to one TOML table that names the source and key in every error.

    Parameters
    ----------
    source : str
        The file path, ``builtin:NAME`` or ``--param``.
    table : mapping
        The table's contents.
    where : str
        The table's dotted name (``""`` for the top level, ``"obstacles[2]"``).
    error : HexakitError subclass
        What a refusal raises (default :class:`~hexakit.errors.ScenarioError`).
    """

    def __init__(
        self,
        source: str,
        table: Mapping[str, Any],
        where: str = "",
        error: type[HexakitError] = ScenarioError,
    ) -> None:
        self.source, self.table, self.where, self.error = source, table, where, error
        self.used: set[str] = set()

    def key_name(self, key: str) -> str:
        """The dotted name of ``key`` in this table."""
        return f"{self.where}.{key}" if self.where else key

    def fail(self, key: str, allowed: str, got: object) -> HexakitError:
        """The error for ``key``: it must be ``allowed``, and was ``got``."""
        return self.error(
            f"{self.source}: {self.key_name(key)} must be {allowed}, got {describe(got)}"
        )

    def has(self, key: str) -> bool:
        """Whether the table holds ``key``."""
        return key in self.table

    def number(
        self,
        key: str,
        default: float | None = None,
        *,
        positive: bool = False,
        non_negative: bool = False,
        maximum: float | None = None,
        magnitude: float | None = None,
        minimum: float | None = None,
    ) -> float:
        """A finite number; ``default`` when absent (required when ``default`` is None).

        ``positive`` / ``non_negative`` / ``minimum`` bound it below, ``maximum`` above,
        and ``magnitude`` bounds its absolute value.
        """
        self.used.add(key)
        if key not in self.table:
            if default is None:
                raise self.error(f"{self.source}: {self.key_name(key)} is required (a number)")
            return default
        v = self.table[key]
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise self.fail(key, "a finite number", v)
        if positive and v <= 0:
            raise self.fail(key, "a positive number", v)
        if non_negative and v < 0:
            raise self.fail(key, "a number >= 0", v)
        if minimum is not None and v < minimum:
            top = f" and <= {maximum:g}" if maximum is not None else ""
            raise self.fail(key, f"a number >= {minimum:g}{top}", v)
        if maximum is not None and v > maximum:
            low = "> 0" if positive else ">= 0" if non_negative else None
            rng = f"a number {low} and <= {maximum:g}" if low else f"a number <= {maximum:g}"
            raise self.fail(key, rng, v)
        if magnitude is not None and abs(v) > magnitude:
            raise self.fail(key, f"a number between {-magnitude:g} and {magnitude:g}", v)
        return float(v)

    def integer(self, key: str, default: int, *, minimum: int, maximum: int | None = None) -> int:
        """A whole number in ``[minimum, maximum]``; ``default`` when absent."""
        self.used.add(key)
        v = self.table.get(key, default)
        ok = not isinstance(v, bool) and isinstance(v, int) and v >= minimum
        if ok and maximum is not None and v > maximum:
            ok = False
        if not ok:
            allowed = f"a whole number >= {minimum}" + (
                f" and <= {maximum}" if maximum is not None else ""
            )
            raise self.fail(key, allowed, v)
        return int(v)

    def boolean(self, key: str, default: bool) -> bool:
        """true or false; ``default`` when absent."""
        self.used.add(key)
        v = self.table.get(key, default)
        if not isinstance(v, bool):
            raise self.fail(key, "true or false", v)
        return v

    def string(self, key: str, default: str | None = None, *, choices: tuple[str, ...] = ()) -> str:
        """A string (one of ``choices`` when given); required when ``default`` is None."""
        self.used.add(key)
        if key not in self.table and default is None:
            raise self.error(f"{self.source}: {self.key_name(key)} is required (a string)")
        v = self.table.get(key, default)
        if not isinstance(v, str) or (choices and v not in choices):
            allowed = "one of " + ", ".join(repr(c) for c in choices) if choices else "a string"
            raise self.fail(key, allowed, v)
        return v

    def required_table(self, key: str) -> TableReader:
        """The sub-table ``key``, which must be present."""
        if key not in self.table:
            raise self.error(f"{self.source}: the table [{self.key_name(key)}] is required")
        v = self.table[key]
        self.used.add(key)
        if not isinstance(v, dict):
            raise self.fail(key, "a table", v)
        return TableReader(self.source, v, self.key_name(key), self.error)

    def sub(self, key: str) -> TableReader | None:
        """The sub-table ``key``, or None when absent."""
        self.used.add(key)
        if key not in self.table:
            return None
        v = self.table[key]
        if not isinstance(v, dict):
            raise self.fail(key, "a table", v)
        return TableReader(self.source, v, self.key_name(key), self.error)

    def done(self, allowed: tuple[str, ...] | None = None) -> None:
        """Refuse any key that was not read (``allowed`` lists them all, when given)."""
        unknown = sorted(set(self.table) - self.used)
        if unknown:
            where = f"[{self.where}]" if self.where else "the top level"
            names = ", ".join(sorted(allowed if allowed is not None else self.used))
            raise self.error(
                f"{self.source}: unknown key {describe(unknown[0])} in {where}; allowed: {names}"
            )


def read_dataclass(
    cls: type[T], reader: TableReader, skip: tuple[str, ...] = (), base: T | None = None
) -> T:
    """An instance of the frozen dataclass ``cls``, its fields read from ``reader``.

    Each field's kind (float, int, bool, str) is that of its default, so the dataclass
    is the one home of its defaults; a field absent from the table keeps its default,
    or its value in ``base`` (an instance read before: keys on top of keys, each read once).
    Unknown keys are refused. Range checks are the dataclass's own (``__post_init__``
    raising :class:`~hexakit.errors.InputError`); their message is re-raised naming the
    source. ``skip`` names keys the caller has read already (e.g. ``name``).
    """
    if not dataclasses.is_dataclass(cls):  # pragma: no cover - a programming error
        raise TypeError(f"{cls!r} is not a dataclass")
    values: dict[str, Any] = {}
    names = tuple(f.name for f in dataclasses.fields(cls) if f.init)
    defaults = cls() if base is None else base
    for name in names:
        if name not in reader.table:
            reader.used.add(name)
            if base is not None:
                values[name] = getattr(base, name)
            continue
        default = getattr(defaults, name)
        if isinstance(default, bool):
            values[name] = reader.boolean(name, default)
        elif isinstance(default, int):
            values[name] = reader.integer(name, default, minimum=-(2**62))
        elif isinstance(default, float):
            values[name] = reader.number(name, default)
        elif isinstance(default, str):
            values[name] = reader.string(name, default)
        else:  # pragma: no cover - settings are numbers, flags and strings
            raise TypeError(f"{cls.__name__}.{name}: unsupported setting type {type(default)}")
    reader.used.update(skip)
    reader.done(allowed=names + skip)
    try:
        return cls(**values)
    except InputError as exc:
        # The dataclass names a field "Owner.key must ...": name it as the table does
        # ("controller.key"), as the type checks above do; any other message as it is.
        owner, dot, rest = str(exc).partition(".")
        key, _, tail = rest.partition(" ")
        if dot and owner.isidentifier() and key in names:
            raise reader.error(f"{reader.source}: {reader.key_name(key)} {tail}") from None
        raise reader.error(f"{reader.source}: [{reader.where or 'settings'}] {exc}") from None


def parse_assignments(
    items: list[str] | tuple[str, ...], source: str = "--param"
) -> dict[str, Any]:
    """``["KEY=VALUE", ...]`` as a table; each VALUE is read as a TOML value.

    ``speed_mps=0.08`` is a number, ``default_side=right`` (a bare word) a string,
    ``boundary_following=false`` a flag.
    """
    table: dict[str, Any] = {}
    for item in items:
        key, sep, raw = item.partition("=")
        key = key.strip()
        if not sep or not key or not key.replace("_", "").isalnum():
            raise InputError(f"{source}: {describe(item)} must be KEY=VALUE (e.g. speed_mps=0.08)")
        raw = raw.strip()
        try:
            value = tomllib.loads(f"v = {raw}")["v"]
        except (tomllib.TOMLDecodeError, RecursionError):
            value = raw
        table[key] = value
    return table
