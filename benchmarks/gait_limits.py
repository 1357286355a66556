"""The body-height limits of walking: the lowest crouch that still walks, the highest step.

For the PhantomX on flat ground, through the whole loop (gait, IK, servos, contact): walk
forward with a height offset (crouch) or a step height (``MotionCommand.step_height``)
and report the body height, the highest swing foot and the speed reached::

    python benchmarks/gait_limits.py
"""

from __future__ import annotations

from hexakit.gait import MotionCommand
from hexakit.iwa import FixedCommand
from hexakit.sim import Simulation
from hexakit.world import parse_scenario

EMPTY = """
name = "limits"
duration_s = 4.0
[start]
x = 0.0
y = 0.0
[goal]
x = 50.0
y = 50.0
"""


def measure(command: MotionCommand) -> tuple[float, float, float]:
    """(body height [m], highest foot above the ground [m], speed [m/s]) after 2 s."""
    log = Simulation(parse_scenario(EMPTY, "limits"), FixedCommand(command)).run()
    late = log.t >= 2.0
    t, x = log.t[late], log.pose[late, 0]
    return (
        float(log.pose[late, 2].mean()),
        float(log.feet_world[late][..., 2].max()),
        float((x[-1] - x[0]) / (t[-1] - t[0])),
    )


def main() -> None:
    print("crouch (height offset, m) at 0.05 and 0.1 m/s: body height, speed")
    for dh in (-0.01, -0.015, -0.02, -0.025):
        row = [measure(MotionCommand(vx=v, height=dh)) for v in (0.05, 0.1)]
        print(f"  {dh:+.3f}: " + "   ".join(f"{z:.4f} m {s:.3f} m/s" for z, _, s in row))
    print("step asked 0.10 m (the gait lowers it to what fits): highest foot, speed")
    for dh in (0.0, 0.01, 0.02, 0.03):
        row = [measure(MotionCommand(vx=v, height=dh, step_height=0.1)) for v in (0.05, 0.1)]
        print(f"  body {dh:+.2f}: " + "   ".join(f"{a:.4f} m {s:.3f} m/s" for _, a, s in row))


if __name__ == "__main__":
    main()
