"""rail_lateral_stiffness through the packed FMU: 0 (the default) keeps the rigid rail and its
rail_y outputs at 0; with 3e7 N/m the rail heads' springs and dampers carry Q
(k_r y + c_r dy/dt = Q); a value in the refused gap between 0 and 1e6 N/m is an error naming
the variable."""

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


@pytest.mark.parametrize("newton_mode, atol", [(6, 1e-2), (7, 2.0)])
def test_flexible_rail_carries_q_on_its_spring_and_damper(fmu_path, newton_mode, atol):
    k = 3e7
    # RAIL_LATERAL_DAMPING of wagon.rs (docs/wagon.md): the published fastener damping
    # 5e4 N s/m carried through the beam on a Winkler foundation, 8e4 N s/m per wheel.
    c = 8e4
    h = 1e-4
    r = simulate_fmu(fmu_path, stop_time=0.05, output_interval=h,
                     start_values={"speed": 80.0, "rail_lateral_stiffness": k,
                                   "newton_mode": newton_mode},
                     output=RAIL_Y + Q)
    for y, q in zip(RAIL_Y, Q):
        # rail_y is outwards positive like Q; at every internal step (the output interval)
        # k y + c (y - y_prev) / h = Q, backward Euler's damper. newton_mode 6 solves it inside
        # every residual to 1e-6 N; 7 (the default) makes y a Newton unknown, and the outputs
        # are a step's last residual, one correction before its accepted state (from which
        # the next step's damper starts): they balance to that correction, 0.53 N at most
        # here (docs/wagon.md, "The rail heads as Newton unknowns").
        yv = r[y]
        np.testing.assert_allclose(k * yv[1:] + c * np.diff(yv) / h, r[q][1:], atol=atol)
    assert max(np.abs(r[y]).max() for y in RAIL_Y) > 1e-6


def test_stiffness_in_the_refused_gap_is_an_error(fmu_path):
    with pytest.raises(FMICallException):
        run(fmu_path, rail_lateral_stiffness=5e5)
