"""Assembly of a run from a scenario: the scenario read and checked, its controller made.

A scenario's ``[controller]`` table holds the name of a registered controller and that
controller's own parameters. The world does not know the controllers (it keeps the
table as written); here each key is read once, into the controller's ``Params``: the
file's keys when the scenario is loaded (:func:`load`, refused as a
:class:`~hexakit.errors.ScenarioError` naming the file), ``--param`` overrides on top
of them (:func:`controller_for`, an :class:`~hexakit.errors.InputError` naming the
flag), and the controller is made from that ``Params`` object.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

from hexakit.errors import InputError, ScenarioError
from hexakit.iwa import Controller
from hexakit.iwa.registry import DEFAULT_CONTROLLER, controller_from_params, make_params
from hexakit.world import Scenario, load_scenario

__all__ = ["controller_for", "load", "scenario_params"]


def scenario_params(scenario: Scenario) -> Any:
    """The ``Params`` of the controller the scenario's ``[controller]`` table names (the
    default controller when it names none), read from that table's keys."""
    table = scenario.controller
    return make_params(table.name, table.params, table.source, ScenarioError)


def controller_for(
    scenario: Scenario,
    name: str | None = None,
    overrides: Mapping[str, Any] | None = None,
    source: str = "--param",
) -> Controller:
    """The controller a scenario asks for (its ``[controller]`` table), or ``name`` instead.

    The table's keys are that controller's parameters; they apply when ``name`` is None
    or names the table's controller. ``overrides`` (from ``--param KEY=VALUE``) go on
    top, checked the same way. A table without ``name`` means the default controller
    (:data:`~hexakit.iwa.registry.DEFAULT_CONTROLLER`).
    """
    table = scenario.controller
    file_name = table.name if table.name is not None else DEFAULT_CONTROLLER
    chosen = file_name if name is None else name
    if chosen == file_name:
        params = scenario_params(scenario)  # the file's own keys
    else:
        params = make_params(chosen, {}, source, InputError)  # the other one's defaults
    if overrides:
        params = make_params(chosen, overrides, source, InputError, base=params)
    return controller_from_params(chosen, params)


def load(name_or_path: str | Path) -> Scenario:
    """A scenario (built-in name, file path, or ``-`` for standard input), fully checked.

    :func:`hexakit.world.load_scenario` checks everything the world knows; this also
    checks the ``[controller]`` table against that controller's parameters, so a bad
    controller key is refused when the file is read.
    """
    scenario = load_scenario(name_or_path)
    scenario_params(scenario)
    return scenario
