"""The controller registry: every controller hexakit can run, by name, in one place.

A controller is a class with

- ``name`` (a class attribute: the name used by ``--controller`` and ``[controller]``),
- ``summary`` (a class attribute: one line for ``hexakit controllers``),
- ``Params`` (a class attribute: a frozen dataclass of its parameters, units in the
  field names, validated in ``__post_init__``; the one home of their defaults),
- a constructor taking one ``Params`` instance, and the
  :class:`~hexakit.iwa.interface.Controller` methods.

Adding a controller is one new file in :mod:`hexakit.iwa` and one entry in
:data:`CONTROLLERS` below. The simulation, the CLI (``hexakit run --controller NAME
--param KEY=VALUE``, ``hexakit controllers``), the board and scenario files
(``[controller] name = "..."`` plus that controller's own keys) all read this table.

Examples
--------
>>> from hexakit.iwa.registry import make_controller
>>> c = make_controller("go-to-goal", {"speed_mps": 0.08})
>>> c.name, c.params.speed_mps
('go-to-goal', 0.08)
>>> make_controller("warp")  # doctest: +ELLIPSIS
Traceback (most recent call last):
...
hexakit.errors.InputError: <memory>: unknown controller 'warp'; the controllers are: bug2, ...
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from typing import Any

from hexakit.config import TableReader, read_dataclass
from hexakit.errors import HexakitError, InputError
from hexakit.iwa.algorithm import IWA
from hexakit.iwa.bug2 import Bug2
from hexakit.iwa.dwa import DWA
from hexakit.iwa.goal import GoToGoal
from hexakit.iwa.interface import Controller
from hexakit.iwa.navigator import Navigator
from hexakit.iwa.paper import PaperIWA

CONTROLLERS: dict[str, Any] = {
    GoToGoal.name: GoToGoal,
    IWA.name: IWA,
    PaperIWA.name: PaperIWA,
    Bug2.name: Bug2,
    DWA.name: DWA,
    Navigator.name: Navigator,
}
"""Every registered controller class, by name."""

DEFAULT_CONTROLLER = IWA.name
"""The controller of a scenario that names none (and of ``hexakit run`` without one)."""


def controller_names() -> tuple[str, ...]:
    """The registered names, sorted."""
    return tuple(sorted(CONTROLLERS))


def controller_class(
    name: str | None, source: str = "<memory>", error: type[HexakitError] = InputError
) -> Any:
    """The class registered as ``name`` (None: :data:`DEFAULT_CONTROLLER`)."""
    chosen = DEFAULT_CONTROLLER if name is None else name
    if chosen not in CONTROLLERS:
        raise error(
            f"{source}: unknown controller {chosen!r}; the controllers are: "
            f"{', '.join(controller_names())}"
        )
    return CONTROLLERS[chosen]


def make_params(
    name: str | None,
    table: Mapping[str, Any] | None = None,
    source: str = "<memory>",
    error: type[HexakitError] = InputError,
    where: str = "controller",
    base: Any = None,
) -> Any:
    """The ``Params`` of controller ``name`` from ``table`` (defaults for absent keys).

    Every key must be a parameter of that controller; types and ranges are checked, and
    a refusal names ``source``, the key and what is allowed. ``base``: a ``Params`` read
    before (a scenario's ``[controller]`` table) whose values the absent keys keep, so
    ``--param`` overrides go on top of the file's keys, each key read once.
    """
    cls = controller_class(name, source, error)
    reader = TableReader(source, dict(table or {}), where, error)
    return read_dataclass(cls.Params, reader, base=base)


def make_controller(
    name: str | None = None,
    table: Mapping[str, Any] | None = None,
    source: str = "<memory>",
    error: type[HexakitError] = InputError,
) -> Controller:
    """A new controller ``name`` (None: the default) with parameters from ``table``."""
    return controller_from_params(name, make_params(name, table, source, error))


def controller_from_params(name: str | None, params: Any) -> Controller:
    """A new controller ``name`` (None: the default) with its ``Params`` already read
    (:func:`make_params`): nothing is validated twice."""
    cls = controller_class(name)
    if not isinstance(params, cls.Params):
        raise InputError(
            f"controller {cls.name!r} takes a {cls.Params.__name__}, got {type(params).__name__}"
        )
    controller: Controller = cls(params)
    return controller


def params_dict(controller: Controller) -> dict[str, Any]:
    """A controller's parameters as a plain dict (for logs and ``--from-log``).

    ``{}`` for a controller without dataclass parameters (a hand-made test controller).
    """
    params = getattr(controller, "params", None)
    if params is None or not dataclasses.is_dataclass(params) or isinstance(params, type):
        return {}
    return dataclasses.asdict(params)


def describe_controllers() -> str:
    """One line per registered controller: its name and summary (``hexakit controllers``)."""
    width = max(len(n) for n in CONTROLLERS)
    lines = []
    for name in controller_names():
        mark = " (default)" if name == DEFAULT_CONTROLLER else ""
        lines.append(f"{name:<{width}}  {CONTROLLERS[name].summary}{mark}")
    return "\n".join(lines)
