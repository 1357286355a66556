"""The speed work (issue 12) changes no result beyond floating-point noise.

``multi`` as main ran it before the rework (commit f965ea6): its metrics (``hexakit run
multi --json``, rounded as printed) and, to full precision, the final pose and the
extremes the metrics come from. The rebuilt joint control and kinematics must reproduce
them to 1e-9. A change that moves them on purpose updates these numbers and says why.
"""

from __future__ import annotations

import numpy as np
import pytest

from hexakit.sim import Simulation, load

METRICS_BEFORE = {
    "scenario": "multi",
    "controller": "iwa",
    "stop_reason": "goal",
    "sim_time_s": 63.29,
    "reached_goal": True,
    "time_to_goal_s": 63.29,
    "path_length_m": 5.016357,
    "collisions": 0,
    "min_clearance_m": 0.056275,
    "min_stability_margin_m": 0.067426,
    "rms_tracking_error_deg": 0.397996,
    "max_penetration_m": 0.0,
}
#: x, y, z [m], roll, pitch, yaw [rad] at the end, world frame.
FINAL_POSE_BEFORE = [
    4.250196880808767,
    0.0076933881789141055,
    0.10999745493665122,
    1.0818865809177474e-05,
    -4.624033701195178e-05,
    -0.031037336878293166,
]
MIN_CLEARANCE_BEFORE_M = 0.056274594646768206
MIN_MARGIN_BEFORE_M = 0.0674262212191962
FINAL_JOINT_SUM_BEFORE_RAD = -8.903138252030065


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
