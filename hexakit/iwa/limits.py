"""The motion commands the gait can carry out unchanged: the limits every controller keeps.

The gait (:class:`~hexakit.gait.GaitGenerator`) scales a command down when its stance
stroke would leave a leg's reach, and slews each velocity toward the command at bounded
rates. A controller that asks for more than that is not obeyed as it thinks; so every
hexakit controller keeps its commands inside :data:`GAIT_LIMITS`, and the dynamic window
(:mod:`hexakit.iwa.dwa`) takes its window from it.

The velocity limits are the PhantomX tripod gait's at its default cycle (1 s): walking
straight it reaches 0.227 m/s forward, 0.192 m/s sideways and more than 1 rad/s turning
before it scales a command down (``tests/iwa/test_limits.py`` checks these commands pass
unscaled). The acceleration limits are the gait's own slew rates, read from
:class:`~hexakit.gait.GaitConfig` (their one home).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from hexakit.errors import InputError
from hexakit.gait.command import MotionCommand
from hexakit.gait.generator import GaitConfig

_GAIT = GaitConfig()


@dataclass(frozen=True)
class CommandLimits:
    """Bounds on a motion command's velocity and on how fast it may change.

    Attributes
    ----------
    max_vx_mps : float, m/s
        Largest forward or backward speed.
    max_vy_mps : float, m/s
        Largest crab speed.
    max_wz_radps : float, rad/s
        Largest turn rate.
    max_linear_accel_mps2 : float, m/s²
        The gait's slew limit on vx and vy.
    max_angular_accel_radps2 : float, rad/s²
        The gait's slew limit on wz.
    """

    max_vx_mps: float = 0.2
    max_vy_mps: float = 0.15
    max_wz_radps: float = 1.0
    max_linear_accel_mps2: float = _GAIT.max_linear_accel_mps2
    max_angular_accel_radps2: float = _GAIT.max_angular_accel_radps2

    def __post_init__(self) -> None:
        for name, v in vars(self).items():
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise InputError(f"CommandLimits.{name} must be a positive number, got {v!r}")

    def admits(self, command: MotionCommand, slack: float = 1e-9) -> bool:
        """True when ``command``'s velocity is inside these bounds."""
        return (
            abs(command.vx) <= self.max_vx_mps + slack
            and abs(command.vy) <= self.max_vy_mps + slack
            and abs(command.wz) <= self.max_wz_radps + slack
        )


GAIT_LIMITS = CommandLimits()
"""The limits of the default gait on the PhantomX (see the module docstring)."""


@dataclass(frozen=True)
class WalkingSpeeds:
    """The speeds every controller walks at by default: the one home of these numbers.

    Each controller's ``Params`` takes its defaults from :data:`WALKING` (and may be set
    otherwise in a scenario or with ``--param``), so that changing a walking speed here
    changes it for the IWA, its paper form, Bug2, DWA, go-to-goal and the navigator alike.

    Attributes
    ----------
    speed_mps : float, m/s
        Walking forward (half the gait's top forward speed: room to steer).
    follow_speed_mps : float, m/s
        Walking along an obstacle's boundary (slower: the side reading changes fast).
    reverse_speed_mps : float, m/s
        Walking backward (the paper's R1), slower still: the rear is barely seen.
    sidestep_speed_mps : float, m/s
        Crabbing away from a side obstacle (the paper's R3).
    turn_rate_radps : float, rad/s
        Turning in place.
    heading_gain_per_s : float, 1/s
        Turn rate per radian of heading error when steering for a point.
    """

    speed_mps: float = 0.1
    follow_speed_mps: float = 0.08
    reverse_speed_mps: float = 0.06
    sidestep_speed_mps: float = 0.05
    turn_rate_radps: float = 0.5
    heading_gain_per_s: float = 1.5


WALKING = WalkingSpeeds()
"""The default walking speeds (:class:`WalkingSpeeds`)."""


@dataclass(frozen=True)
class PostureLimits:
    """How far the PhantomX's tripod gait can change its body height and its swing.

    Measured through the whole loop (gait, IK, servos, contact) on flat ground by
    ``python benchmarks/gait_limits.py``; the gait's docstring has the table.

    Attributes
    ----------
    max_crouch_m : float, m
        How far the body is lowered to crouch: 1.5 cm (0.095 m above the ground), the
        lowest at which it keeps its speed (2 cm down it walks at a third of it; below
        0.089 m it cannot walk).
    max_step_m : float, m
        The highest swing at the standing height: 4.6 cm at 0.1 m/s.
    robot_top_m : float, m
        The walking robot's top above the ground: its knees at the top of a swing,
        0.166 m (0.138 m standing still, the neutral stance).
    crouched_top_m : float, m
        Its top walking crouched by ``max_crouch_m``: 0.1596 m. The knees rise as the body
        comes down (the legs fold), so a 1.5 cm crouch lowers the body slab by 1.5 cm but
        the robot's top by 6 mm only (2 cm: 1 cm). ``tests/iwa/test_heights.py``
        measures both tops by walking the robot (the world's band,
        :attr:`hexakit.sim.Simulation.robot_band`).
    """

    max_crouch_m: float = 0.015
    max_step_m: float = 0.046
    robot_top_m: float = 0.166
    crouched_top_m: float = 0.1596


POSTURE_LIMITS = PostureLimits()
"""The PhantomX's posture limits (:class:`PostureLimits`)."""
