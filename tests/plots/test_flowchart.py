"""Fig. 5 (the flowcharts, from the transition tables), Fig. 4 (the tuning loop) and the
continuous Fig. 10."""

from __future__ import annotations

import numpy as np
import pytest
from matplotlib.patches import FancyArrowPatch

from hexakit.errors import InputError
from hexakit.iwa import IWA, PaperIWA
from hexakit.iwa.paper import Mode, Transition
from hexakit.plots import figures as figs
from hexakit.plots.flowchart import chart, flowchart, iwa_flowcharts, tuning_loop
from tests.plots.readability import overlapping_texts


@pytest.mark.parametrize("cls", [PaperIWA, IWA])
def test_the_chart_has_one_arrow_per_pair_or_group_of_the_table(cls: type[PaperIWA]) -> None:
    edges, groups = chart(cls.TRANSITIONS)
    covered = {(e.from_mode, e.to_mode, r) for e in edges for r in e.rules}
    covered |= {(m, g.to_mode, g.rule) for g in groups for m in g.sources}
    assert covered == {(t.from_mode, t.to_mode, t.rule) for t in cls.TRANSITIONS}
    fig = flowchart(cls.TRANSITIONS, cls.name)
    arrows = [p for p in fig.axes[0].patches if isinstance(p, FancyArrowPatch)]
    assert len(arrows) == len(edges) + len(groups)
    texts = {t.get_text() for t in fig.axes[0].texts}
    assert {m.value for t in cls.TRANSITIONS for m in (t.from_mode, t.to_mode)} <= texts
    assert {" / ".join(e.rules) for e in edges} <= texts
    key = fig.axes[1].texts[0].get_text()
    assert all(t.condition in key for t in cls.TRANSITIONS)


def test_the_flowcharts_are_readable_no_label_overlaps_another() -> None:
    for fig in iwa_flowcharts().values():
        assert overlapping_texts(fig) == []


def test_a_changed_table_changes_the_picture() -> None:
    table = (*PaperIWA.TRANSITIONS, Transition(Mode.AT_GOAL, Mode.FORWARD, "R9", "a new rule"))
    texts = {t.get_text() for t in flowchart(table, "x").axes[0].texts}
    assert "R9" in texts
    with pytest.raises(InputError, match="empty"):
        flowchart((), "x")


def test_the_tuning_loop_names_every_block() -> None:
    text = " ".join(t.get_text() for t in tuning_loop().axes[0].texts)
    for word in ("IK", "PID", "servo", "IAE", "optimiser", "Eq. 11"):
        assert word in text


def test_fig10_continuous_is_one_run_through_every_motion() -> None:
    run = figs.sequence_run(stretch_s=1.0)
    log = run.log
    assert list(dict.fromkeys(log.controller_state.tolist())) == list(figs.MOTIONS)
    assert log.t[-1] == pytest.approx(4.0)
    fig = figs.fig10_joint_angles_continuous(log)
    lines = fig.axes[0].get_lines()
    assert len(lines) == 3
    assert np.allclose(lines[0].get_ydata(), np.degrees(log.joint_angle[:, 0, 0]))
    assert {t.get_text() for t in fig.axes[0].texts} == set(figs.MOTIONS)
    # one run: no jump where a motion changes (the joints are continuous)
    assert np.max(np.abs(np.diff(log.joint_angle[:, 0, :], axis=0))) < np.radians(5.0)
