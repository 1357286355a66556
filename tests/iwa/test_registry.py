"""The controller registry: names, parameters from tables and files, one home per default."""

from __future__ import annotations

import dataclasses

import pytest

from hexakit.errors import InputError, ScenarioError
from hexakit.iwa.registry import (
    CONTROLLERS,
    DEFAULT_CONTROLLER,
    describe_controllers,
    make_controller,
    make_params,
)
from hexakit.sim import controller_for, load
from hexakit.world import parse_scenario

BASE = """
name = "t"
duration_s = 1.0
[start]
x = 0.0
y = 0.0
[goal]
x = 3.0
y = 0.0
"""


def test_every_controller_follows_the_plug_in_contract() -> None:
    for name, cls in CONTROLLERS.items():
        assert cls.name == name and isinstance(cls.summary, str) and cls.summary
        params = cls.Params()
        assert dataclasses.is_dataclass(params)
        with pytest.raises(dataclasses.FrozenInstanceError):
            setattr(params, dataclasses.fields(params)[0].name, 1.0)
        c = make_controller(name)
        assert c.name == name and c.params == params
        assert name in describe_controllers()
    assert DEFAULT_CONTROLLER in CONTROLLERS


def test_a_table_without_a_name_keeps_the_default_controller() -> None:
    sc = parse_scenario(BASE + "[controller]\nspeed_mps = 0.08\n", "t.toml")
    c = controller_for(sc)
    assert c.name == DEFAULT_CONTROLLER and c.params.speed_mps == 0.08


def test_unknown_keys_and_names_are_refused_when_the_file_is_read(tmp_path: object) -> None:
    from pathlib import Path

    path = Path(str(tmp_path)) / "c.toml"
    path.write_text(BASE + '[controller]\nname = "iwa"\nwarp = 9\n')
    with pytest.raises(ScenarioError, match=r"c\.toml: unknown key 'warp' in \[controller\]"):
        load(path)
    path.write_text(BASE + '[controller]\nname = "warp-drive"\n')
    with pytest.raises(ScenarioError, match="unknown controller 'warp-drive'; the controllers"):
        load(path)
    path.write_text(BASE + '[controller]\nname = "iwa"\nd_min_m = "far"\n')
    with pytest.raises(ScenarioError, match=r"controller\.d_min_m must be a finite number"):
        load(path)


def test_overrides_go_on_top_and_are_checked() -> None:
    sc = parse_scenario(BASE + '[controller]\nname = "iwa"\nspeed_mps = 0.08\n', "t.toml")
    c = controller_for(sc, None, {"d_min_m": 0.5})
    assert c.params.speed_mps == 0.08 and c.params.d_min_m == 0.5
    # another controller than the file's: the file's keys are that controller's, not its
    g = controller_for(sc, "go-to-goal", {"speed_mps": 0.07})
    assert g.name == "go-to-goal" and g.params.speed_mps == 0.07
    with pytest.raises(InputError, match=r"--param: .*d_cr_m"):
        controller_for(sc, None, {"d_cr_m": 0.9})  # Dcr must stay below Dmin
    with pytest.raises(InputError, match="unknown key 'd_min_m'"):
        make_params("go-to-goal", {"d_min_m": 0.5}, "--param")


def test_the_tuning_motions_walk_at_the_iwa_speeds() -> None:
    from hexakit.control.tuning import MotionSpeeds
    from hexakit.iwa import IWAParams

    p, s = IWAParams(), MotionSpeeds()
    for f in dataclasses.fields(s):
        assert getattr(s, f.name) == getattr(p, f.name), f.name


def test_every_controller_walks_at_the_one_set_of_default_speeds() -> None:
    from hexakit.iwa import WALKING

    names = {f.name for f in dataclasses.fields(WALKING)}
    for name, cls in CONTROLLERS.items():
        p = cls.Params()
        for f in dataclasses.fields(p):
            if f.name in names:
                assert getattr(p, f.name) == getattr(WALKING, f.name), (name, f.name)


def test_a_parameter_is_named_one_way_in_every_refusal() -> None:
    """A range check of the dataclass and a type check of the table name the key alike
    (``controller.speed_mps``), and a flag is spelled as TOML spells it."""
    from hexakit.iwa.registry import make_params

    with pytest.raises(InputError, match=r"^f\.toml: controller\.speed_mps must be a positive"):
        make_params("iwa", {"speed_mps": -1.0}, "f.toml")
    with pytest.raises(InputError, match=r"^f\.toml: controller\.speed_mps must be a finite"):
        make_params("iwa", {"speed_mps": "fast"}, "f.toml")
    with pytest.raises(
        InputError, match=r"controller\.speed_mps must be a finite number, got true"
    ):
        make_params("iwa", {"speed_mps": True}, "f.toml")
