"""run_batch: many runs stepped together, each log the log of its run alone (issue 12)."""

from __future__ import annotations

import copy
import dataclasses

import numpy as np
import pytest

from hexakit.errors import InputError, ScenarioError
from hexakit.iwa.registry import make_controller
from hexakit.sim import SimConfig, SimLog, Simulation, load, run_batch


def assert_same_log(got: SimLog, want: SimLog) -> None:
    """Every field equal, bit for bit, but the wall time."""
    for f in dataclasses.fields(SimLog):
        if f.name == "wall_time_s":
            continue
        a, b = getattr(got, f.name), getattr(want, f.name)
        if isinstance(a, np.ndarray):
            assert a.shape == b.shape, f.name
            np.testing.assert_array_equal(a, b, err_msg=f.name)
        elif f.name == "maps":
            assert len(a) == len(b)
            for m, n in zip(a, b, strict=True):
                assert m.t_s == n.t_s
                np.testing.assert_array_equal(m.probability, n.probability)
        elif isinstance(a, float) and np.isnan(a):
            assert np.isnan(b), f.name
        else:
            assert a == b, f.name


def test_each_run_of_a_batch_is_its_run_alone() -> None:
    """Different scenes, different controllers (one with a map), runs ending at different
    ticks (the short one drops out of the batch): every log as if run alone."""
    short = dataclasses.replace(load("front-left"), duration_s=0.8)
    scenes = [load("front-right"), short, load("multi"), load("low-bar"), load("confined")]
    controllers = ["iwa", None, "bug2", "navigator", make_controller("dwa", {}, "test")]
    config = SimConfig(max_steps=250)
    logs = run_batch(scenes, controllers, config)
    assert [log.stop_reason for log in logs] == ["max_steps", "duration", *["max_steps"] * 3]
    for sc, ctrl, log in zip(scenes, controllers, logs, strict=True):
        brain = copy.deepcopy(ctrl) if not isinstance(ctrl, str | None) else None
        if isinstance(ctrl, str):
            brain = make_controller(ctrl, {}, "test")
        assert_same_log(log, Simulation(sc, brain, config).run())
    assert logs[1].meta["controller"]["name"] == "iwa"  # front-left's own: the default
    assert logs[2].meta["controller"]["name"] == "bug2"
    assert len(logs[3].maps) >= 1  # the navigator's map is kept too


def test_a_batch_copies_a_controller_instance() -> None:
    brain = make_controller("iwa", {}, "test")
    logs = run_batch(["front-right", "front-right"], brain, SimConfig(max_steps=60))
    assert_same_log(logs[0], logs[1])
    assert brain.state == make_controller("iwa", {}, "test").state  # never stepped


def test_batch_input_errors() -> None:
    with pytest.raises(InputError, match="one controller per scenario, got 1 controllers for 2"):
        run_batch(["front-right", "front-left"], ["iwa"])
    with pytest.raises(InputError, match="run_batch: unknown controller 'no-such'"):
        run_batch(["front-right"], "no-such")
    with pytest.raises(InputError, match=r"a controller is a Controller .* got int"):
        run_batch(["front-right"], 3)  # type: ignore[arg-type]
    with pytest.raises(InputError, match=r"scenarios must be a list or tuple .* got str"):
        run_batch("front-right")  # type: ignore[arg-type]
    with pytest.raises(InputError, match="config must be a SimConfig, got dict"):
        run_batch(["front-right"], config={"max_steps": 5})  # type: ignore[arg-type]
    with pytest.raises(ScenarioError, match="no-such-scene"):
        run_batch(["no-such-scene"])
    assert run_batch([]) == []
