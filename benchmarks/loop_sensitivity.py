"""How far a last-bit change carries through the closed loop (issue 12).

The speed work asks whether a faster form of an equation may round differently from
the reference (plain floats against numpy, a batched sum against one robot's): the
issue allows floating-point noise, but a loop whose decisions have thresholds could
turn one ulp into a different walk. This measures it. Every built-in scene is run to
its end three times with its own controller: as the code stands, with every IK angle
one ulp larger (``np.nextafter`` on what :func:`hexakit.kinematics.leg._ik_angles`
returns: the gait's targets, its reach guard and its stroke checks), and with the
body's height from the contact one ulp larger (what ``hexakit.sim`` takes from
:func:`hexakit.kinematics.contact._rest`: the band, the beams and the log). For each it
prints whether the runs have the same length, stop reason, stance flags and
controller states, and the largest difference of the pose (m or rad) and the joint
angles (rad) over the whole run. Run:

    .venv/bin/python benchmarks/loop_sensitivity.py            # all 11 scenes, ~2 min
    .venv/bin/python benchmarks/loop_sensitivity.py --scenes multi,rough

Never part of the test run (it patches the library in its own process only).
"""

from __future__ import annotations

import argparse
import contextlib
from collections.abc import Callable, Iterator
from typing import Any

import numpy as np


@contextlib.contextmanager
def _patched(module: Any, name: str, wrap: Callable[[Any], Any]) -> Iterator[None]:
    original = getattr(module, name)
    setattr(module, name, wrap(original))
    try:
        yield
    finally:
        setattr(module, name, original)


def _ik_one_ulp_up(f: Callable[..., Any]) -> Callable[..., Any]:
    def ik(*args: Any, **kwargs: Any) -> Any:
        out = f(*args, **kwargs)
        return np.nextafter(out, np.inf)

    return ik


def _height_one_ulp_up(f: Callable[..., Any]) -> Callable[..., Any]:
    def rest(*args: Any, **kwargs: Any) -> Any:
        r = f(*args, **kwargs)
        return r._replace(z_m=np.nextafter(r.z_m, np.inf))

    return rest


def _run(name: str) -> Any:
    from hexakit.sim import Simulation, load

    return Simulation(load(name)).run()


def _compare(a: Any, b: Any) -> tuple[str, float, float]:
    same = (
        len(a.t) == len(b.t)
        and a.stop_reason == b.stop_reason
        and np.array_equal(a.stance, b.stance)
        and np.array_equal(a.controller_state, b.controller_state)
    )
    n = min(len(a.t), len(b.t))
    dpose = float(np.max(np.abs(a.pose[:n] - b.pose[:n])))
    dq = float(np.max(np.abs(a.joint_angle[:n] - b.joint_angle[:n])))
    return ("same" if same else "DIFFERENT"), dpose, dq


def main() -> None:
    import hexakit.kinematics.leg as leg
    import hexakit.sim as sim
    from hexakit.world.scenario import BUILTIN_SCENARIOS

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenes", default=",".join(BUILTIN_SCENARIOS))
    args = parser.parse_args()
    scenes = [s for s in args.scenes.split(",") if s]
    unknown = [s for s in scenes if s not in BUILTIN_SCENARIOS]
    if unknown:
        parser.error(f"not built-in scenes: {unknown}; allowed: {list(BUILTIN_SCENARIOS)}")
    cases = {
        "IK angles +1 ulp": (leg, "_ik_angles", _ik_one_ulp_up),
        "contact height +1 ulp": (sim, "rest_on_ground_unchecked", _height_one_ulp_up),
    }
    print(f"{'scene':14s} {'ticks':>6s}  {'perturbation':22s} {'steps':9s} max|Δpose|  max|Δq|")
    worst = 0.0
    for name in scenes:
        base = _run(name)
        for label, (module, attr, wrap) in cases.items():
            with _patched(module, attr, wrap):
                other = _run(name)
            verdict, dpose, dq = _compare(base, other)
            worst = max(worst, dpose, dq)
            print(f"{name:14s} {len(base.t):6d}  {label:22s} {verdict:9s} {dpose:9.1e}  {dq:8.1e}")
    print(f"largest difference anywhere: {worst:.1e} (pose m/rad, joints rad)")


if __name__ == "__main__":
    main()
