"""Fig. 5, the IWA's flowchart, drawn from a controller's own transition table.

The paper's Fig. 5 is not in its text. hexakit draws it from
:attr:`PaperIWA.TRANSITIONS <hexakit.iwa.paper.PaperIWA.TRANSITIONS>` (``iwa-paper``) and
:attr:`IWA.TRANSITIONS <hexakit.iwa.algorithm.IWA.TRANSITIONS>` (``iwa``): the table the
controller checks each of its changes of mode against, so the picture cannot disagree
with the code. One box per mode; one arrow per pair of modes, labelled with the rules
that make it; a rule that interrupts many modes (R0, R1, B2...) is one dashed arrow from
a note saying which modes it leaves. The conditions of every rule are listed beside the
chart. Only the boxes' places are chosen here (:data:`LAYOUT`); the arrows, their labels
and the key come from the table.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import NamedTuple

import numpy as np
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg, RendererAgg
from matplotlib.figure import Figure
from matplotlib.patches import FancyArrowPatch, FancyBboxPatch
from matplotlib.text import Text
from matplotlib.transforms import Bbox
from numpy.typing import NDArray

from hexakit.errors import InputError
from hexakit.iwa.paper import Mode, Transition

LAYOUT: dict[Mode, tuple[float, float]] = {
    Mode.AT_GOAL: (0.0, 8.2),
    Mode.SIDESTEP_LEFT: (-3.8, 6.4),
    Mode.SIDESTEP_RIGHT: (3.8, 6.4),
    Mode.FORWARD: (0.0, 4.6),
    Mode.TURN_LEFT: (-4.6, 1.8),
    Mode.ASSESS: (0.0, 1.8),
    Mode.TURN_RIGHT: (4.6, 1.8),
    Mode.REVERSE: (0.0, -1.0),
    Mode.FOLLOW_LEFT: (-8.6, 3.4),
    Mode.FOLLOW_RIGHT: (8.6, 3.4),
    Mode.ESCAPE: (4.6, -1.0),
}
"""Where each mode's box sits (chart units; only the picture's choice)."""

NOTE_OFFSET: dict[Mode, tuple[float, float]] = {
    Mode.AT_GOAL: (-4.6, 0.0),
    Mode.REVERSE: (-4.6, -0.5),
    Mode.ESCAPE: (4.0, -0.5),
    Mode.ASSESS: (-2.3, -1.5),
}
"""Where the note of a rule that leaves many modes sits, from its target (chart units)."""

FloatArray = NDArray[np.float64]

GROUP_MIN_SOURCES = 4
"""A rule leaving at least this many modes for one mode is drawn as one arrow from a note."""

BOX_W, BOX_H = 2.3, 0.6
"""A mode box's size, chart units."""

_MODE_COLOURS = {
    Mode.FORWARD: "#cfe8cf",
    Mode.AT_GOAL: "#b8d8f0",
    Mode.ASSESS: "#fff2b3",
    Mode.REVERSE: "#f6c6c6",
    Mode.ESCAPE: "#f6c6c6",
}


class Edge(NamedTuple):
    """One arrow of the chart: every row of the table from one mode to another."""

    from_mode: Mode
    to_mode: Mode
    rules: tuple[str, ...]


class Group(NamedTuple):
    """One dashed arrow: a rule that leaves many modes for one (``sources``)."""

    rule: str
    to_mode: Mode
    sources: frozenset[Mode]


def chart(table: Sequence[Transition]) -> tuple[list[Edge], list[Group]]:
    """The arrows of the chart of ``table``: edges between two boxes, and groups.

    A (rule, target) with at least :data:`GROUP_MIN_SOURCES` sources is a group; all
    other rows are merged per (from, to) pair into one edge listing their rules.
    """
    by_rule: dict[tuple[str, Mode], set[Mode]] = {}
    for t in table:
        by_rule.setdefault((t.rule, t.to_mode), set()).add(t.from_mode)
    groups = [
        Group(rule, to, frozenset(src))
        for (rule, to), src in by_rule.items()
        if len(src) >= GROUP_MIN_SOURCES
    ]
    grouped = {(g.rule, g.to_mode) for g in groups}
    pairs: dict[tuple[Mode, Mode], list[str]] = {}
    for t in table:
        if (t.rule, t.to_mode) not in grouped:
            rules = pairs.setdefault((t.from_mode, t.to_mode), [])
            if t.rule not in rules:
                rules.append(t.rule)
    return [Edge(a, b, tuple(r)) for (a, b), r in pairs.items()], groups


def _modes(table: Sequence[Transition]) -> list[Mode]:
    seen = {t.from_mode for t in table} | {t.to_mode for t in table}
    return [m for m in Mode if m in seen]


def _anchor(xy: tuple[float, float], toward: tuple[float, float]) -> tuple[float, float]:
    """The point on a box's edge (centre ``xy``) in the direction of ``toward``."""
    dx, dy = toward[0] - xy[0], toward[1] - xy[1]
    sx = (BOX_W / 2) / abs(dx) if dx else np.inf
    sy = (BOX_H / 2) / abs(dy) if dy else np.inf
    s = min(sx, sy, 1.0)
    return xy[0] + dx * s, xy[1] + dy * s


def _sources_text(sources: frozenset[Mode], modes: list[Mode], target: Mode) -> str:
    others = [m for m in modes if m is not target]
    left_out = [m.value for m in others if m not in sources]
    if not left_out:
        return "every other mode"
    if len(left_out) >= len(sources):
        return "\n" + ",\n".join(m.value for m in others if m in sources)
    return "every mode but\n" + ",\n".join(left_out)


def _edge_label(ax: Axes, xy: Sequence[float], text: str) -> Text:
    return ax.text(
        xy[0],
        xy[1],
        text,
        ha="center",
        va="center",
        fontsize=7.5,
        bbox={"boxstyle": "round,pad=0.15", "fc": "white", "ec": "none", "alpha": 0.95},
        zorder=5,
    )


_ALONG = (0.5, 0.4, 0.6, 0.3, 0.7, 0.22, 0.78)
"""Where along its arrow a label may sit (fraction of the way), in the order tried."""


def _arc_points(
    ax: Axes, start: tuple[float, float], end: tuple[float, float], rad: float
) -> FloatArray:
    """Points of matplotlib's ``arc3`` curve at :data:`_ALONG`, in data coordinates (the
    curve is a quadratic Bezier whose control point is ``rad`` times the chord off its
    middle, in display coordinates)."""
    c0, c2 = ax.transData.transform([start, end])
    d = c2 - c0
    c1 = (c0 + c2) / 2 + rad * np.array([d[1], -d[0]])
    t = np.array(_ALONG)[:, None]
    pts = (1 - t) ** 2 * c0 + 2 * t * (1 - t) * c1 + t**2 * c2
    out: FloatArray = ax.transData.inverted().transform(pts)
    return out


def _place_labels(
    ax: Axes, labels: list[tuple[FloatArray, str]], taken: list[Bbox], renderer: RendererAgg
) -> None:
    """Put each label at the first of its candidate points where its box overlaps no
    box already taken (the modes, the notes, earlier labels); else where it overlaps
    least."""
    for candidates, text in labels:
        t = _edge_label(ax, candidates[0], text)
        best, best_hits = candidates[0], None
        for xy in candidates:
            t.set_position(xy)
            box = t.get_window_extent(renderer).padded(2)
            hits = sum(box.overlaps(other) for other in taken)
            if best_hits is None or hits < best_hits:
                best, best_hits = xy, hits
            if hits == 0:
                break
        t.set_position(best)
        taken.append(t.get_window_extent(renderer).padded(2))


def flowchart(table: Sequence[Transition], title: str) -> Figure:
    """Fig. 5: the flowchart of ``table`` (a controller's ``TRANSITIONS``).

    Parameters
    ----------
    table : sequence of Transition
        Every change of mode the controller can make.
    title : str
        The figure's title (e.g. the controller's name).

    Returns
    -------
    Figure
        Boxes for the modes, arrows labelled with the rules, and beside them the key:
        each rule's condition, as the table states it.
    """
    if not table:
        raise InputError("flowchart: the transition table is empty; it needs at least one row")
    modes = _modes(table)
    missing = [m.value for m in modes if m not in LAYOUT]
    if missing:
        raise InputError(f"flowchart: no place in LAYOUT for the modes {missing}")
    edges, groups = chart(table)
    fig = Figure(figsize=(16.0, 8.5))  # fixed axes: labels are placed in display space
    renderer = FigureCanvasAgg(fig).get_renderer()  # type: ignore[no-untyped-call]
    ax = fig.add_axes((0.005, 0.01, 0.76, 0.93))
    key = fig.add_axes((0.77, 0.01, 0.225, 0.93))
    xs = [LAYOUT[m][0] for m in modes]
    ys = [LAYOUT[m][1] for m in modes]
    notes_x = [LAYOUT[g.to_mode][0] + NOTE_OFFSET.get(g.to_mode, (0.0, 0.0))[0] for g in groups]
    ax.set(
        xlim=(min(xs + notes_x) - 1.6, max(xs + notes_x) + 1.6),
        ylim=(min(ys) - 1.6, max(ys) + 0.6),
    )
    ax.set_axis_off()
    ax.set_title(title, fontsize=11)
    taken: list[Bbox] = []  # display boxes the edge labels must not cover
    for g in groups:  # a note beside the target, with a dashed arrow into it
        tx, ty = LAYOUT[g.to_mode]
        if g.to_mode not in NOTE_OFFSET:
            raise InputError(f"flowchart: no place in NOTE_OFFSET for the note into {g.to_mode}")
        k = [h for h in groups if h.to_mode is g.to_mode].index(g)  # stacked if several
        note = (tx + NOTE_OFFSET[g.to_mode][0], ty + NOTE_OFFSET[g.to_mode][1] - 0.9 * k)
        text = f"{g.rule}: from {_sources_text(g.sources, modes, g.to_mode)}"
        taken.append(
            ax.text(
                *note,
                text,
                ha="center",
                va="center",
                fontsize=7.5,
                color="#8a2be2",
                bbox={"boxstyle": "round,pad=0.3", "fc": "white", "ec": "#8a2be2", "ls": "--"},
                zorder=5,
            )
            .get_window_extent(renderer)
            .padded(2)
        )
        ax.add_patch(
            FancyArrowPatch(
                note,
                _anchor((tx, ty), note),
                arrowstyle="-|>",
                mutation_scale=12,
                lw=1.0,
                ls="--",
                color="#8a2be2",
                zorder=1,
            )
        )
    for m in modes:
        x, y = LAYOUT[m]
        ax.add_patch(
            FancyBboxPatch(
                (x - BOX_W / 2, y - BOX_H / 2),
                BOX_W,
                BOX_H,
                boxstyle="round,pad=0,rounding_size=0.15",
                fc=_MODE_COLOURS.get(m, "#e6e6e6"),
                ec="0.2",
                zorder=6,
            )
        )
        ax.text(x, y, m.value, ha="center", va="center", fontsize=8.5, weight="bold", zorder=7)
        corners = ax.transData.transform(
            [(x - BOX_W / 2, y - BOX_H / 2), (x + BOX_W / 2, y + BOX_H / 2)]
        )
        taken.append(Bbox(corners))
    pairs = {(e.from_mode, e.to_mode) for e in edges}
    labels = []
    for e in edges:
        a, b = LAYOUT[e.from_mode], LAYOUT[e.to_mode]
        start, end = _anchor(a, b), _anchor(b, a)
        rad = 0.15 if (e.to_mode, e.from_mode) in pairs else 0.0
        ax.add_patch(
            FancyArrowPatch(
                start,
                end,
                arrowstyle="-|>",
                mutation_scale=12,
                lw=1.1,
                color="0.25",
                connectionstyle=f"arc3,rad={rad}",
                zorder=2,
            )
        )
        labels.append((_arc_points(ax, start, end, rad), " / ".join(e.rules)))
    _place_labels(ax, labels, taken, renderer)
    conditions: dict[str, list[str]] = {}
    for t in table:
        if t.condition not in conditions.setdefault(t.rule, []):
            conditions[t.rule].append(t.condition)
    lines = [
        f"{rule}:\n" + "\n".join(f"   {c}" for c in conds) for rule, conds in conditions.items()
    ]
    key.text(
        0.0,
        1.0,
        "Each rule, as the table states it\n(h: hysteresis)\n\n" + "\n".join(lines),
        ha="left",
        va="top",
        fontsize=8,
        family="monospace",
        transform=key.transAxes,
    )
    key.set_axis_off()
    return fig


def iwa_flowcharts() -> dict[str, Figure]:
    """Fig. 5 for ``iwa-paper`` and ``iwa``, keyed by the file stem."""
    from hexakit.iwa.algorithm import IWA
    from hexakit.iwa.paper import PaperIWA

    charts = {
        f"fig5-flowchart-{cls.name}": flowchart(
            cls.TRANSITIONS, f"Fig. 5 — {cls.name}: modes and the rules between them"
        )
        for cls in (PaperIWA, IWA)
    }
    # B5's postures change beside the modes (any mode may step or crouch): their table,
    # listed under the chart, as the code holds it (IWA.POSTURES).
    lines = [f"{a} → {b}  ({rule})" for a, b, rule, _ in IWA.POSTURES]
    charts[f"fig5-flowchart-{IWA.name}"].text(
        0.785,
        0.02,
        "B5 body height, beside every mode:\n" + "\n".join(lines),
        fontsize=7,
        va="bottom",
        ha="left",
        family="monospace",
    )
    return charts


# --------------------------------------------------------------- Fig. 4
_LOOP_BOXES: dict[str, tuple[float, float, str]] = {
    "gait": (1.2, 3.0, "gait + IK (Eq. 4-10)\nfoot paths -> joint\ntargets θ_ijd(t) [rad]"),
    "sum": (3.35, 3.0, "e_ij = θ_ijd − θ_ij\n(Eq. 12)"),
    "pid": (5.4, 3.0, "PID, one per joint\nkp, ki, kd\n-> torque [N·m]"),
    "servo": (
        7.75,
        3.0,
        "servo model\ninertia, damping,\ntorque & speed limits\n+ stance gravity load",
    ),
    "iae": (3.35, 1.0, "IAE per joint (Eq. 11)\nf_ij = ∫ |e_ij(t)| dt\n[rad·s]"),
    "opt": (6.55, 1.0, "optimiser\nNelder-Mead, differential\nevolution or genetic"),
}
"""Fig. 4's blocks: (x, y, text), chart units."""


def tuning_loop() -> Figure:
    """Fig. 4: the tuning loop. The gait's inverse kinematics gives each joint's target;
    the PID drives the servo model; the error's integral (IAE, Eq. 11-12) scores the
    gains; the optimiser (``hexakit tune``, :mod:`hexakit.control.tuning`) proposes new
    gains, which closes the outer loop."""
    fig = Figure(figsize=(11.0, 4.6))
    ax = fig.add_axes((0.01, 0.01, 0.98, 0.88))
    w, h = 1.85, 1.05
    for key, (x, y, text) in _LOOP_BOXES.items():
        colour = "#fff2b3" if key in ("iae", "opt") else "#e6e6e6"
        ax.add_patch(
            FancyBboxPatch(
                (x - w / 2, y - h / 2),
                w,
                h,
                boxstyle="round,pad=0,rounding_size=0.1",
                fc=colour,
                ec="0.2",
            )
        )
        ax.text(x, y, text, ha="center", va="center", fontsize=8.5)

    def arrow(
        a: tuple[float, float], b: tuple[float, float], text: str = "", colour: str = "0.2"
    ) -> None:
        ax.add_patch(
            FancyArrowPatch(a, b, arrowstyle="-|>", mutation_scale=13, lw=1.3, color=colour)
        )
        if text:
            ax.text(
                (a[0] + b[0]) / 2,
                (a[1] + b[1]) / 2 + 0.14,
                text,
                ha="center",
                va="bottom",
                fontsize=8,
                color="0.15",
            )

    def edge(key: str, side: str) -> tuple[float, float]:
        x, y, _ = _LOOP_BOXES[key]
        dx = {"left": -w / 2, "right": w / 2}.get(side, 0.0)
        dy = {"top": h / 2, "bottom": -h / 2}.get(side, 0.0)
        return x + dx, y + dy

    arrow(edge("gait", "right"), edge("sum", "left"), "θ_d")
    arrow(edge("sum", "right"), edge("pid", "left"), "e")
    arrow(edge("pid", "right"), edge("servo", "left"), "τ")
    # the inner feedback: the servo's angle back to the error
    sx, sy = edge("servo", "bottom")
    ex, ey = edge("sum", "bottom")
    ax.plot([sx, sx, ex + 0.35, ex + 0.35], [sy, 2.05, 2.05, ey], color="0.2", lw=1.3)
    arrow((ex + 0.35, 2.1), (ex + 0.35, ey), "")
    ax.text(sx + 0.08, 2.12, "θ (measured)", fontsize=8, ha="left", va="bottom")
    arrow((ex - 0.35, ey), edge("iae", "top"), "")
    ax.text(ex - 0.45, 2.1, "|e|", fontsize=8, ha="right", va="center")
    arrow(edge("iae", "right"), edge("opt", "left"), "f_ij (18 costs, or Σ f_ij)")
    ox, oy = edge("opt", "right")
    px, py = edge("pid", "bottom")
    ax.plot([ox, ox + 0.35, ox + 0.35, px + 0.5], [oy, oy, 1.85, 1.85], color="#8a2be2", lw=1.4)
    arrow((px + 0.5, 1.85), (px + 0.5, py), "", colour="#8a2be2")
    ax.text(ox + 0.42, 1.3, "new gains\n(kp, ki, kd)", fontsize=8, color="#8a2be2", va="center")
    ax.set(xlim=(0.1, 9.0), ylim=(0.3, 3.7))
    ax.set_axis_off()
    fig.suptitle(
        "Fig. 4 — tuning loop: the optimiser minimises the IAE of each joint "
        "(hexakit tune; hexakit.control.tuning)",
        fontsize=11,
    )
    return fig


__all__ = ["LAYOUT", "Edge", "Group", "chart", "flowchart", "iwa_flowcharts", "tuning_loop"]
