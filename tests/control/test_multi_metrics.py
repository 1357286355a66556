"""The speed work (issue 12) changes no result beyond floating-point noise.

``multi`` as main ran it (``hexakit run multi --json``, rounded as printed) and, to full
precision, the final pose and the extremes the metrics come from. The rebuilt joint
control and kinematics reproduced main's f965ea6 numbers to 1e-9 (3e-14 at most). A change
that moves them on purpose updates these numbers and says why:

- issue 11 (real 2.5D): the body rests on its lowest feet (contact from the kinematics,
  not the gait's flags: 63.29 → 64.38 s), and ``multi`` gained a 2 cm bar that the robot
  steps over with its body raised (64.45 s; a foot on the bar shifts the support for a
  moment, hence the small least margin, 0.7 mm).
- issue 11, the sensors on a raised body: the beams ride with the body (its height above
  the terrain under its centre), no longer with its height above the feet's ground, so
  with its feet on the bar the body's beams are 2 cm higher than before (64.45 → 64.84 s).
"""

from __future__ import annotations

import numpy as np
import pytest

from hexakit.sim import Simulation, load

METRICS_BEFORE = {
    "scenario": "multi",
    "controller": "iwa",
    "stop_reason": "goal",
    "sim_time_s": 64.84,
    "reached_goal": True,
    "time_to_goal_s": 64.84,
    "path_length_m": 5.037507,
    "collisions": 0,
    "min_clearance_m": 0.055613,
    "min_stability_margin_m": 0.000702,
    "rms_tracking_error_deg": 0.480382,
    "max_penetration_m": 0.0,
}
#: x, y, z [m], roll, pitch, yaw [rad] at the end, world frame.
FINAL_POSE_BEFORE = [
    4.25016881901954,
    0.007707399184111421,
    0.10999667561223926,
    -1.2692846230281637e-05,
    -4.728270825238241e-05,
    -0.0310084669681463,
]
MIN_CLEARANCE_BEFORE_M = 0.05561296730003035
MIN_MARGIN_BEFORE_M = 0.0007023796087570096
FINAL_JOINT_SUM_BEFORE_RAD = -8.873667244269619


def test_multi_as_before_the_rework() -> None:
    log = Simulation(load("multi")).run()
    metrics = log.metrics()
    for key in ("wall_time_s", "real_time_factor"):
        metrics.pop(key)
    assert metrics == METRICS_BEFORE
    np.testing.assert_allclose(log.pose[-1], FINAL_POSE_BEFORE, rtol=0, atol=1e-9)
    assert float(log.clearance.min()) == pytest.approx(MIN_CLEARANCE_BEFORE_M, abs=1e-9)
    assert float(log.stability_margin.min()) == pytest.approx(MIN_MARGIN_BEFORE_M, abs=1e-9)
    assert float(log.joint_angle[-1].sum()) == pytest.approx(FINAL_JOINT_SUM_BEFORE_RAD, abs=1e-9)
