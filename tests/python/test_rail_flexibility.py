"""rail_lateral_stiffness through the packed FMU: 0 (the default) keeps the rigid rail and its
rail_y outputs at 0; 3e7 N/m moves the rail heads by Q / k_r; a value in the refused gap
between 0 and 1e6 N/m is an error naming the variable."""

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.fmi1 import FMICallException

RAIL_Y = [f"wheelset[{i}].{side}.rail_y" for i in range(1, 5) for side in ("left", "right")]
Q = [f"wheelset[{i}].{side}.Q" for i in range(1, 5) for side in ("left", "right")]


def run(fmu_path, **start):
    return simulate_fmu(fmu_path, stop_time=0.1, output_interval=0.01,
                        start_values={"speed": 80.0, **start}, output=RAIL_Y + Q + ["x"])


def test_rigid_default_has_no_rail_deflection(fmu_path, md):
    declared = {v.name: v for v in md.modelVariables}["rail_lateral_stiffness"]
    assert float(declared.start) == 0.0 and declared.causality == "parameter"
    r = run(fmu_path)
    for name in RAIL_Y:
        assert np.all(r[name] == 0.0), name


def test_flexible_rail_deflects_by_q_over_k(fmu_path):
    k = 3e7
    r = run(fmu_path, rail_lateral_stiffness=k)
    for y, q in zip(RAIL_Y, Q):
        # rail_y is outwards positive like Q, and y_r = Q / k_r at every step (to the 1e-6 N
        # force tolerance of the solve).
        np.testing.assert_allclose(r[y] * k, r[q], atol=1e-3)
    assert max(np.abs(r[y]).max() for y in RAIL_Y) > 1e-6


def test_stiffness_in_the_refused_gap_is_an_error(fmu_path):
    with pytest.raises(FMICallException):
        run(fmu_path, rail_lateral_stiffness=5e5)
