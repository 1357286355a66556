"""Every tutorial runs headless as a script, reaches its checkpoints, and writes its files
under ``$HEXAKIT_TUTORIAL_OUT``, never into the folder it is run from."""

from __future__ import annotations

import os
import runpy
from pathlib import Path

import matplotlib.pyplot as plt
import pytest

TUTORIALS = sorted((Path(__file__).parent.parent / "tutorials").glob("[0-9][0-9]_*.py"))


def test_there_are_tutorials() -> None:
    assert len(TUTORIALS) >= 2


@pytest.mark.parametrize("path", TUTORIALS, ids=lambda p: p.stem)
def test_tutorial_runs(path: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    cwd, out = tmp_path / "cwd", tmp_path / "out" / "not made yet"  # the tutorial makes it
    cwd.mkdir()
    monkeypatch.chdir(cwd)
    monkeypatch.setenv("MPLBACKEND", "Agg")
    monkeypatch.setenv("HEXAKIT_TUTORIAL_QUICK", "1")
    monkeypatch.setenv("HEXAKIT_TUTORIAL_OUT", os.fspath(out))
    try:
        runpy.run_path(os.fspath(path), run_name="__main__")
    finally:
        plt.close("all")
    assert list(out.glob("*.png")), "a tutorial should draw at least one figure under OUT"
    assert not list(cwd.iterdir()), f"{path.name} wrote into the current folder"
