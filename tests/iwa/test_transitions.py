"""The transition tables (Fig. 5): every change of mode is in the table, and every row
of the table can happen.

The controllers are driven by made-up readings: random walks (readings, poses and time
steps drawn at random, with a fixed seed), then single random decisions from snapshots
taken in every mode reached. ``_enter`` raises :class:`TransitionError` on a change the
table does not list, so the walks also check the first half; the union of the events
must be the whole table (no row that can never fire).
"""

from __future__ import annotations

import copy

import numpy as np
import pytest

from hexakit.iwa import IWA, Observation, PaperIWA
from hexakit.iwa.paper import Mode, Transition, TransitionError, rule_of
from tests.iwa.test_scenes import SHARED_RUNS, run

NAMES = ("front", "R1", "R2", "R3", "L1", "L2", "L3")
GOAL = (3.0, 0.0, 0.25)
VARIANTS = {
    PaperIWA: [{}],
    IWA: [{}, {"boundary_following": False, "loop_detection": False}],
}


def _observe(rng: np.random.Generator, state: dict, p_goal: float = 0.01) -> Observation:  # type: ignore[type-arg]
    """The next made-up observation of a random walk (``state`` carries it on)."""
    state["t"] += rng.choice([0.05, 0.5, 3.0], p=[0.6, 0.3, 0.1])
    if rng.random() < 0.3:
        change = rng.random(7) < 0.4
        state["d"] = np.where(change, rng.choice([1.0, rng.uniform(0.05, 1.0)], 7), state["d"])
    if rng.random() < 0.5:
        x, y, yaw = np.add(state["pose"], rng.normal(0, [0.1, 0.1, 0.5]))
        state["pose"] = (float(np.clip(x, -0.4, 0.4)), float(np.clip(y, -0.4, 0.4)), yaw)
    x, y, _ = state["pose"]
    goal = (x, y, 0.25) if rng.random() < p_goal else GOAL
    return Observation(state["t"], state["d"].copy(), NAMES, state["pose"], goal)


def explore(cls: type[PaperIWA], seed: int = 7) -> set[tuple[str, str, str]]:
    """(from, to, rule) of every change of mode seen driving ``cls`` at random: random
    walks of 200 decisions, then a few random decisions from snapshots taken in every
    mode the walks reached (so rare modes are explored as much as common ones)."""
    rng = np.random.default_rng(seed)
    seen: set[tuple[str, str, str]] = set()
    snapshots: dict[Mode, list[tuple[PaperIWA, dict]]] = {}  # type: ignore[type-arg]
    for params in VARIANTS[cls]:
        for _ in range(40):
            c = cls(cls.Params(**params))
            state = {"t": 0.0, "d": rng.uniform(0.1, 1.0, 7), "pose": (0.0, 0.0, 0.0)}
            for _ in range(200):
                mode = c.mode
                c.decide(_observe(rng, state))
                if c.mode is not mode and len(snapshots.setdefault(c.mode, [])) < 12:
                    snapshots[c.mode].append((copy.deepcopy(c), copy.deepcopy(state)))
            seen |= {(e.from_mode, e.to_mode, rule_of(e.cause)) for e in c.events}
    for group in snapshots.values():
        for c0, s0 in group:
            for _ in range(30):
                c, state = copy.deepcopy(c0), copy.deepcopy(s0)
                c.events.clear()
                for _ in range(rng.integers(1, 4)):
                    if rng.random() < 0.2:
                        state["t"] += 25.0  # long enough for B2's no-progress rule
                    c.decide(_observe(rng, state, p_goal=0.1))
                seen |= {(e.from_mode, e.to_mode, rule_of(e.cause)) for e in c.events}
    return seen


def rows(table: tuple[Transition, ...]) -> set[tuple[str, str, str]]:
    return {(t.from_mode.value, t.to_mode.value, t.rule) for t in table}


@pytest.mark.parametrize("cls", [PaperIWA, IWA])
def test_every_row_of_the_table_fires_and_nothing_else(cls: type[PaperIWA]) -> None:
    seen = explore(cls, 2) | explore(cls, 5)  # either covers the table: margin for change
    table = rows(cls.TRANSITIONS)
    assert seen - table == set()  # (also enforced by _enter)
    assert table - seen == set(), "rows that never fired"


@pytest.mark.parametrize("cls", [PaperIWA, IWA])
def test_the_table_has_no_duplicates_and_only_the_controllers_modes(cls: type[PaperIWA]) -> None:
    table = cls.TRANSITIONS
    assert len(rows(table)) == len(table)
    assert all(t.from_mode is not t.to_mode for t in table)
    assert all(t.condition and t.rule for t in table)
    modes = {t.from_mode for t in table} | {t.to_mode for t in table}
    paper_only = set(Mode) - {Mode.FOLLOW_LEFT, Mode.FOLLOW_RIGHT, Mode.ESCAPE}
    assert modes == (paper_only if cls is PaperIWA else set(Mode))


def test_the_priority_rules_read_their_modes_from_the_table() -> None:
    assert PaperIWA.sources("R2") == {Mode.FORWARD, Mode.SIDESTEP_LEFT, Mode.SIDESTEP_RIGHT}
    assert IWA.sources("R2") == PaperIWA.sources("R2") | {Mode.FOLLOW_LEFT, Mode.FOLLOW_RIGHT}
    assert Mode.AT_GOAL not in IWA.sources("R0") | IWA.sources("R1") | IWA.sources("B2")


def test_a_change_outside_the_table_is_refused() -> None:
    c = PaperIWA()
    obs = Observation(0.0, np.ones(7), NAMES, (0.0, 0.0, 0.0), GOAL)
    with pytest.raises(TransitionError, match="FORWARD -> FOLLOW_LEFT"):
        c._enter(Mode.FOLLOW_LEFT, obs, "B1: not the paper's")
    with pytest.raises(TransitionError, match="'R9'"):
        c._enter(Mode.REVERSE, obs, "R9: no such rule")


@SHARED_RUNS
@pytest.mark.parametrize("controller", ["iwa-paper", "iwa"])
@pytest.mark.parametrize("scene", ["front-right", "front-left"])
def test_the_scenes_events_are_rows_of_the_table(scene: str, controller: str) -> None:
    log, _ = run(scene, controller)  # shared with test_scenes (on one worker: run once)
    assert log.events
    table = rows((PaperIWA if controller == "iwa-paper" else IWA).TRANSITIONS)
    if controller == "iwa":  # B5's postures, beside the modes
        table |= {(a, b, rule) for a, b, rule, _ in IWA.POSTURES}
    assert {(e["from_mode"], e["to_mode"], rule_of(e["cause"])) for e in log.events} <= table
