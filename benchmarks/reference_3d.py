"""hexakit's body motion against an independent full-3D rigid-body simulation (MuJoCo).

The same robot (built as MJCF from :class:`~hexakit.geometry.HexapodGeometry`: a
free-floating body with the robot's mass, 18 hinge joints placed by the DH table, a
sphere at each foot with friction 0.8 on a flat floor) is driven by the joint angles
of a hexakit run (its log's ``joint_angle``, the joints as they really moved), through
stiff position servos. MuJoCo then decides, from contact forces and friction, how the
body moves. The table compares the body's displacement and yaw per gait cycle, in
steady walking, with hexakit's own (its stance odometry).

Run it (MuJoCo is the optional ``reference`` extra: ``pip install -e '.[reference]'``)::

    python benchmarks/reference_3d.py                 # the table, this checkout
    python benchmarks/reference_3d.py --timestep 0.00025   # convergence: halve the step

The reference is converged when halving its time step changes its numbers by much
less than the differences it measures (see ``--timestep``).
"""

from __future__ import annotations

import argparse
import math
import sys
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

import hexakit
from hexakit.gait import MotionCommand
from hexakit.geometry import HexapodGeometry
from hexakit.iwa import FixedCommand
from hexakit.sim import SimLog, Simulation
from hexakit.world import parse_scenario

FOOT_RADIUS_M = 0.002  # small: hexakit's feet are points (a big sphere rolls, adding r·Δθ)
FRICTION = 0.8
LINK_MASS_KG = 0.01  # each of the 18 links: light, as hexakit's model neglects them
SERVO_KP = 5000.0  # N·m/rad: stiff position servos (0.6 N·m of load → 0.12 mrad)
SERVO_KV = 6.0  # N·m·s/rad: about critical with the armature
SETTLE_S = 1.0  # the robot stands on its first joint angles before the replay

EMPTY = """
name = "reference"
duration_s = {duration}
[start]
x = 0.0
y = 0.0
[goal]
x = 50.0
y = 50.0
"""

MOTIONS = {
    "walk 0.05 m/s": MotionCommand.forward(0.05),
    "walk 0.10 m/s": MotionCommand.forward(0.1),
    "walk 0.20 m/s": MotionCommand.forward(0.2),
    "crab 0.10 m/s": MotionCommand.crab_left(0.1),
    "turn 0.5 rad/s": MotionCommand.turn_left(0.5),
}


def hexakit_run(command: MotionCommand, duration_s: float) -> SimLog:
    sc = parse_scenario(EMPTY.format(duration=duration_s), "reference")
    return Simulation(sc, FixedCommand(command)).run()


def _quat_rz(yaw: float) -> str:
    return f"{math.cos(yaw / 2):.12g} 0 0 {math.sin(yaw / 2):.12g}"


def _link_placement(alpha: float, a: float, d: float, offset: float) -> tuple[str, str]:
    """pos and quat of the next DH frame in this one, after the joint: Rz(offset)·Tz(d)·Tx(a)·Rx(α)."""
    c, s = math.cos(offset), math.sin(offset)
    pos = f"{c * a:.12g} {s * a:.12g} {d:.12g}"
    qz = np.array([math.cos(offset / 2), 0, 0, math.sin(offset / 2)])
    qx = np.array([math.cos(alpha / 2), math.sin(alpha / 2), 0, 0])
    w1, x1, y1, z1 = qz
    w2, x2, y2, z2 = qx
    q = (
        w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
        w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
        w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
        w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
    )
    return pos, " ".join(f"{v:.12g}" for v in q)


def mjcf(geometry: HexapodGeometry, timestep: float) -> str:
    """The robot as an MJCF model: free body, 18 DH hinges, sphere feet, position servos."""
    legs, actuators = [], []
    for i, (leg, mount, yaw) in enumerate(
        zip(geometry.legs, geometry.mounts, geometry.mount_yaw, strict=True)
    ):
        t = leg.dh_table()
        inner = f'<geom type="sphere" size="{FOOT_RADIUS_M}" mass="{LINK_MASS_KG}" class="foot"/>'
        # Build from the foot inwards: link k's body holds joint k and, placed at its DH
        # transform, link k+1's body.
        for k in reversed(range(len(t))):
            pos, quat = _link_placement(t.alpha[k], t.a[k], t.d[k], t.theta_offset[k])
            child = f'<body pos="{pos}" quat="{quat}">{inner}</body>'
            name = f"leg{i}_j{k}"
            link = (
                f'<geom type="capsule" fromto="0 0 0 {pos}" size="0.006" mass="{LINK_MASS_KG}" '
                'contype="0" conaffinity="0"/>'
            )
            inner = f'<joint name="{name}" type="hinge" axis="0 0 1"/>{link}{child}'
            if k > 0:
                inner = f"<body>{inner}</body>"
            actuators.append(
                f'<position joint="{name}" kp="{SERVO_KP}" kv="{SERVO_KV}" ctrlrange="-4 4"/>'
            )
        mx, my, mz = mount
        legs.append(f'<body pos="{mx} {my} {mz}" quat="{_quat_rz(yaw)}">{inner}</body>')
    legs_mass = 18 * 2 * LINK_MASS_KG
    body_mass = geometry.body_mass_kg - legs_mass
    xs = [p[0] for p in geometry.outline]
    ys = [p[1] for p in geometry.outline]
    half = (
        0.5 * (max(xs) - min(xs)),
        0.5 * (max(ys) - min(ys)),
        0.5 * getattr(geometry, "body_thickness_m", 0.04),
    )
    z0 = geometry.standing_height + FOOT_RADIUS_M + 0.002
    # The actuators are listed leg by leg, joint 0..2, to match hexakit's (6, 3) order.
    acts = []
    for i in range(6):
        acts += [a for a in actuators if f'"leg{i}_j' in a][::-1]
    return f"""
<mujoco model="hexakit">
  <option timestep="{timestep}" gravity="0 0 -9.81" integrator="implicitfast"/>
  <default>
    <joint armature="0.002" damping="0.01"/>
    <default class="foot">
      <geom condim="3" friction="{FRICTION} 0.005 0.0001" solref="0.004 1"/>
    </default>
  </default>
  <worldbody>
    <geom name="floor" type="plane" size="20 20 0.1" friction="{FRICTION} 0.005 0.0001"
          solref="0.004 1"/>
    <body name="torso" pos="0 0 {z0}">
      <freejoint/>
      <geom type="box" size="{half[0]} {half[1]} {half[2]}" mass="{body_mass}"
            contype="0" conaffinity="0"/>
      {"".join(legs)}
    </body>
  </worldbody>
  <actuator>{"".join(acts)}</actuator>
</mujoco>
"""


class Motion(NamedTuple):
    """Body displacement per gait cycle (m, in the body's heading frame at the start of
    the measurement) and yaw per cycle (rad)."""

    dx: float
    dy: float
    dyaw: float


def _per_cycle(x: np.ndarray, y: np.ndarray, yaw: np.ndarray, cycles: float) -> Motion:
    c, s = math.cos(yaw[0]), math.sin(yaw[0])
    ddx, ddy = x[-1] - x[0], y[-1] - y[0]
    return Motion(
        (c * ddx + s * ddy) / cycles, (-s * ddx + c * ddy) / cycles, (yaw[-1] - yaw[0]) / cycles
    )


def mujoco_replay(log: SimLog, timestep: float) -> tuple[np.ndarray, np.ndarray]:
    """Drive the MJCF robot with the log's joint angles: body (x, y, yaw) at the log's times."""
    import mujoco

    model = mujoco.MjModel.from_xml_string(mjcf(log.geometry, timestep))
    data = mujoco.MjData(model)
    q = log.joint_angle.reshape(len(log.t), 18)
    t_log = np.concatenate([[0.0], log.t])
    q_log = np.concatenate([q[:1], q])
    data.qpos[7:] = q[0]
    data.ctrl[:] = q[0]
    while data.time < SETTLE_S:
        mujoco.mj_step(model, data)
    t0 = data.time
    out = np.empty((len(log.t), 3))
    k = 0
    while k < len(log.t):
        t = data.time - t0
        data.ctrl[:] = [np.interp(t, t_log, q_log[:, j]) for j in range(18)]
        mujoco.mj_step(model, data)
        if data.time - t0 >= log.t[k] - 1e-9:
            qw, qx, qy, qz = data.qpos[3:7]
            yaw = math.atan2(2 * (qw * qz + qx * qy), 1 - 2 * (qy * qy + qz * qz))
            out[k] = (data.qpos[0], data.qpos[1], yaw)
            k += 1
    return log.t.copy(), out


@dataclass
class Row:
    motion: str
    hexakit: Motion
    reference: Motion

    @property
    def displacement_error(self) -> float:
        """|hexakit − reference| / |reference| of the displacement per cycle."""
        h, r = np.array(self.hexakit[:2]), np.array(self.reference[:2])
        return float(np.linalg.norm(h - r) / max(np.linalg.norm(r), 1e-9))

    @property
    def yaw_error(self) -> float:
        """(hexakit − reference) / reference of the yaw per cycle (turning only)."""
        return (self.hexakit.dyaw - self.reference.dyaw) / self.reference.dyaw

    @property
    def error(self) -> float:
        """The figure held to 5%: yaw when turning in place, displacement otherwise."""
        turning = abs(self.reference.dyaw) > 10 * abs(self.reference.dx) + 0.05
        return abs(self.yaw_error) if turning else self.displacement_error


def compare(
    command: MotionCommand, name: str, duration_s: float = 8.0, timestep: float = 0.0005
) -> Row:
    """One motion: hexakit's run and its MuJoCo replay, per cycle over the steady part."""
    log = hexakit_run(command, duration_s)
    cycle = 1.0  # the scenario's gait cycle (s)
    t, ref = mujoco_replay(log, timestep)
    steady = t >= 2.0 - 1e-9
    cycles = (t[steady][-1] - t[steady][0]) / cycle
    yaw_h = np.unwrap(log.pose[steady, 5])
    yaw_r = np.unwrap(ref[steady, 2])
    return Row(
        name,
        _per_cycle(log.pose[steady, 0], log.pose[steady, 1], yaw_h, cycles),
        _per_cycle(ref[steady, 0], ref[steady, 1], yaw_r, cycles),
    )


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--timestep", type=float, default=0.0005, help="MuJoCo step, s")
    p.add_argument("--duration", type=float, default=8.0, help="run length, s")
    args = p.parse_args(argv)
    print(f"hexakit {hexakit.__version__} from {hexakit.__file__}")
    print(f"MuJoCo time step {args.timestep} s; per gait cycle (1 s) over t = 2 s … end\n")
    head = (
        f"{'motion':<16}{'hexakit dx,dy [mm]':>22}{'reference dx,dy [mm]':>24}"
        f"{'yaw h/ref [mrad]':>20}{'error':>9}"
    )
    print(head)
    print("-" * len(head))
    for name, cmd in MOTIONS.items():
        r = compare(cmd, name, args.duration, args.timestep)
        h, f = r.hexakit, r.reference
        print(
            f"{name:<16}{h.dx * 1e3:>11.2f},{h.dy * 1e3:>9.2f}{f.dx * 1e3:>13.2f},"
            f"{f.dy * 1e3:>9.2f}{h.dyaw * 1e3:>10.1f}/{f.dyaw * 1e3:<8.1f}{r.error:>9.1%}"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
