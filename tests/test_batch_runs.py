"""run_batch: many runs stepped together, each log the log of its run alone (issue 12)."""

from __future__ import annotations

import copy
import dataclasses
import math
from collections.abc import Callable

import numpy as np
import pytest

from hexakit.errors import BatchError, InputError, ScenarioError
from hexakit.gait import MotionCommand
from hexakit.iwa import Observation
from hexakit.iwa.registry import make_controller
from hexakit.sim import SimConfig, SimLog, Simulation, controller_for, load, run_batch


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


class Faulty:
    """The IWA until ``after_s``, then ``output()`` as its decision (a controller with a
    bug: no command, or a NaN in one)."""

    name = "faulty"

    def __init__(self, after_s: float, output: Callable[[], object]) -> None:
        self.inner = make_controller("iwa", {}, "test")
        self.after_s, self.output = after_s, output

    @property
    def params(self) -> object:
        return self.inner.params

    @property
    def state(self) -> str:
        return self.inner.state

    def reset(self) -> None:
        self.inner.reset()

    def decide(self, obs: Observation) -> MotionCommand:
        if obs.time_s >= self.after_s:
            return self.output()  # type: ignore[return-value]
        return self.inner.decide(obs)


def nan_command() -> MotionCommand:
    return MotionCommand(vx=math.nan)


def test_a_run_that_fails_stops_and_the_others_finish() -> None:
    """A controller returning None, another a NaN command, a third failing at its first
    decision: each stops with its log up to its last tick and its error; the other runs
    finish, each log its run alone; BatchError names the failed runs."""
    config = SimConfig(max_steps=80)
    scenes = ["front-right", "multi", "front-left", "low-bar", "front"]
    brains = [
        "iwa",
        Faulty(0.3, lambda: None),
        "bug2",
        Faulty(0.5, nan_command),
        Faulty(0.0, nan_command),
    ]
    with pytest.raises(BatchError) as caught:
        run_batch(scenes, brains, config)
    err = caught.value
    assert sorted(err.failures) == [1, 3, 4]
    assert isinstance(err.failures[3], InputError) and "finite" in str(err.failures[3])
    text = str(err)
    assert "3 of 5 runs failed, the other 2 finished" in text
    assert "run 1 ('multi', controller 'faulty') in the tick from t = 0.30 s" in text
    assert "decide() must return a MotionCommand, got NoneType" in text
    logs = err.logs
    assert logs[4] is None  # it failed in its first tick: nothing to log
    for i, t_fail in ((1, 0.3), (3, 0.5)):
        log = logs[i]
        assert log is not None and log.stop_reason == "error"
        assert log.t[-1] == pytest.approx(t_fail)  # every tick before the failing one
        assert "MotionCommand" in log.meta["error"]
    for i in (0, 2):  # the others: as if run alone
        got = logs[i]
        assert got is not None
        want = Simulation(load(scenes[i]), make_controller(brains[i], {}, "test"), config).run()
        assert_same_log(got, want)


def test_a_run_alone_that_fails_keeps_its_log_and_raises() -> None:
    sim = Simulation(load("front"), Faulty(0.25, nan_command), SimConfig(max_steps=60))
    with pytest.raises(InputError, match=r"MotionCommand\.vx must be finite"):
        sim.run()
    log = sim.log()
    assert log.stop_reason == "error" and log.t[-1] == pytest.approx(0.25)
    assert log.meta["error"].startswith("InputError: MotionCommand.vx must be finite")


def test_a_mixed_batch_of_24_runs_is_each_run_alone() -> None:
    """Issue 21's test: 24 runs of every built-in scene, random fields, a heightmap and
    rough ground under obstacles, noisy sensors, all six controllers and four durations
    (runs drop out at different ticks), stepped together: every log as if run alone."""
    from hexakit.iwa.registry import CONTROLLERS
    from hexakit.world import BUILTIN_SCENARIOS, Heightmap, Rough
    from hexakit.world.fields import random_field

    rng = np.random.default_rng(21)
    heights = tuple(tuple(row) for row in rng.uniform(0.0, 0.02, (30, 60)).round(4).tolist())
    scenes = [load(name) for name in BUILTIN_SCENARIOS]
    scenes += [random_field(seed) for seed in (2100, 2101, 2102, 2103, 2104, 2105)]
    scenes += [
        dataclasses.replace(random_field(2106), terrain=Heightmap(0.1, (-1.0, -1.5), heights)),
        dataclasses.replace(random_field(2107), terrain=Rough(0.015, 0.4, 7)),
        dataclasses.replace(
            load("multi"), sensors=dataclasses.replace(load("multi").sensors, noise_std_m=0.02)
        ),
    ]
    scenes += [random_field(seed) for seed in (2108, 2109, 2110, 2111)]
    durations = (0.6, 1.2, 2.0, 30.0)
    scenes = [dataclasses.replace(sc, duration_s=durations[i % 4]) for i, sc in enumerate(scenes)]
    names = list(CONTROLLERS)
    controllers = [names[i % len(names)] for i in range(len(scenes))]
    assert len(scenes) >= 20 and set(controllers) == set(CONTROLLERS)
    config = SimConfig(max_steps=160)
    logs = run_batch(scenes, controllers, config)
    assert {log.stop_reason for log in logs} == {"duration", "max_steps"}
    for sc, name, log in zip(scenes, controllers, logs, strict=True):
        assert_same_log(log, Simulation(sc, controller_for(sc, name), config).run())


def test_a_batch_error_pickles_whole() -> None:
    """A process pool sends it back to the caller (the arena's workers)."""
    import pickle

    err = BatchError("run_batch: 1 of 2 runs failed", {1: InputError("bad")}, [None, None])
    back = pickle.loads(pickle.dumps(err))
    assert str(back) == str(err) and back.logs == [None, None]
    assert isinstance(back.failures[1], InputError) and str(back.failures[1]) == "bad"


def test_a_failed_run_is_over_and_says_when_its_failing_tick_began() -> None:
    """Stepped by hand: the failing tick raises, then the run is done (no half tick is
    stepped again), its last record says why, and the time is the failing tick's start."""
    sim = Simulation(load("front"), Faulty(0.25, lambda: None), SimConfig(max_steps=60))
    with pytest.raises(InputError, match=r"got NoneType at t = 0\.25 s"):
        while sim.step():
            pass
    assert sim.done and sim.failed_at_s == pytest.approx(0.25)
    again = sim.step()  # over: the record of its end, not another tick
    assert again.done and again.stop_reason == "error" and not again
    assert sim.log().t[-1] == pytest.approx(0.25)


class BrokenLog(Faulty):
    """Fails at 0.2 s, and its events cannot be read afterwards (the log asks for them)."""

    @property
    def events(self) -> list:  # type: ignore[type-arg]
        raise RuntimeError("events broke")


def test_a_failed_run_whose_log_cannot_be_made_is_none_and_the_others_are_kept() -> None:
    config = SimConfig(max_steps=40)
    with pytest.raises(BatchError) as caught:
        run_batch(["front", "front-left"], [BrokenLog(0.2, nan_command), "iwa"], config)
    err = caught.value
    assert err.logs[0] is None and err.logs[1] is not None
    assert "its log could not be made: RuntimeError: events broke" in str(err)
    alone = Simulation(load("front-left"), make_controller("iwa", {}, "test"), config).run()
    assert_same_log(err.logs[1], alone)
