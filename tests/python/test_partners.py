"""The partner FMUs of partners/ (docs/coupling.md, issue 13 item 6), packed by scripts/pack
beside RailWagon.fmu: each validated like RailWagon (fmpy's validation, a simulation, fmutool's
check) and its physics checked through the FMU."""

import os
import sys
import subprocess

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

from conftest import REPO, TARGET, make_slave
from test_c_api import run_c_smoke

VENV_BIN = os.path.dirname(sys.executable)
PARTNERS = ["SpeedProfile", "RailGeometry", "DraftGear"]


def partner(name):
    path = TARGET / "fmu" / f"{name}.fmu"
    assert path.is_file(), f"{path} is missing: pack it with ./scripts/pack"
    return str(path)


@pytest.mark.parametrize("name", PARTNERS)
def test_validate_fmu_finds_no_problem(name):
    assert validate_fmu(partner(name)) == []


@pytest.mark.parametrize("name", PARTNERS)
def test_fmutool_check_passes(name):
    r = subprocess.run([os.path.join(VENV_BIN, "fmutool"), "-input", partner(name), "-check"],
                       capture_output=True, text=True)
    out = r.stdout + r.stderr
    assert r.returncode == 0, out
    assert "CRITICAL" not in out and "ERROR" not in out, out
    assert "No semantic error" in out, out


def test_c_importer_drives_rail_geometry(tmp_path):
    # tests/c/fmi2_smoke.c (dlopen, no fmpy) on RailGeometry.so: wheelset 1 set at x = 10 m,
    # the centre of the shipped file's left-rail dip, whose row gives -5 mm exactly (a spline
    # through its rows passes through them), held over the ten and eleven 0.01 s steps, an
    # FMU state restored after fmi2Error between them. (SpeedProfile has no Real parameter or
    # input for the program to set.)
    path = partner("RailGeometry")
    md = read_model_description(path)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    run_c_smoke(tmp_path, extract(path, str(tmp_path / "geo")), md, vr["wheelset[1].track_x"],
                10.0, vr["wheelset[1].left.rail.z"], -0.005, -0.005)


def test_c_importer_drives_draft_gear(tmp_path):
    # tests/c/fmi2_smoke.c on DraftGear.so: the trailing wagon's coupler point set 0.1 m
    # ahead of the leading one's (at its start value 0): the connection is 0.1 m in buff, each
    # of the two gears travels half of what exceeds the half slack (25.4 mm), held over the
    # ten and eleven steps and across the restored FMU state.
    path = partner("DraftGear")
    md = read_model_description(path)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    travel = 0.5 * (0.1 - 0.0254)
    run_c_smoke(tmp_path, extract(path, str(tmp_path / "gear")), md, vr["trail.coupler.front.x"],
                0.1, vr["gear_travel"], repr(travel), repr(travel))


def _gear_curve(x):
    """The default gear's loading curve (TF-880 rating, docs/coupling.md), N, x in m."""
    inch, lbf = 0.0254, 4.4482216152605
    xr, fr, er = 2.93 * inch, 566000 * lbf, 45520 * 0.3048 * lbf
    xm, fm = 3.15 * inch, 858000 * lbf
    n = fr * xr / er - 1
    return np.where(x <= xr, fr * (np.abs(x) / xr) ** n, fr + (fm - fr) * (x - xr) / (xm - xr))


def test_draft_gear_closes_on_its_curve_and_releases_on_the_unloading_curve(tmp_path):
    # Through fmpy, the trailing coupler point driven 0 -> 0.15 m -> 0 (a triangle, 1 s each
    # way, the leading one at 0): each gear travels (d - 25.4 mm) / 2 up to 62.3 mm. With the
    # default (r = 1, elastic) the force is the loading curve at every output point, the two
    # wagons' forces equal and opposite. With r = 0.5, closing is on the same curve; released,
    # the force lies between r F_L and F_L, reaches r F_L (the wedges slip) and is 0 again in
    # the slack; the loop dissipates energy: the work in exceeds the work out.
    signal = np.array([(0.0, 0.0), (1.0, 0.15), (2.0, 0.0)],
                      dtype=[("time", np.float64), ("trail.coupler.front.x", np.float64)])
    runs = {}
    for r in (1.0, 0.5):
        runs[r] = simulate_fmu(partner("DraftGear"), stop_time=2.0, output_interval=0.01,
                               input=signal, start_values={"gear.unloading_ratio": r},
                               validate=True)
    e = runs[1.0]
    # fmpy's input is linear in time between the signal's rows, set at each step's start and
    # held: the outputs recorded at t are those of the input at t - 0.01 s.
    d = np.interp(np.maximum(e["time"] - 0.01, 0.0), signal["time"],
                  signal["trail.coupler.front.x"])
    np.testing.assert_allclose(e["deflection"], d, rtol=0, atol=1e-12)
    d = e["deflection"]
    x = np.maximum(0.5 * (d - 0.0254), 0.0)
    np.testing.assert_allclose(e["force"], _gear_curve(x), rtol=1e-9, atol=1e-6)
    assert np.all(e["trail.coupler.front.Fx"] == -e["lead.coupler.rear.Fx"])
    assert e["force"].max() > 1e6
    f = runs[0.5]
    closing, release = e["time"] <= 1.01, (e["time"] > 1.01) & (x > 0)
    np.testing.assert_allclose(f["force"][closing], e["force"][closing], rtol=1e-9, atol=1e-6)
    fl = _gear_curve(x[release])
    assert np.all(f["force"][release] <= fl * (1 + 1e-9) + 1e-6)
    assert np.all(f["force"][release] >= 0.5 * fl * (1 - 1e-9) - 1e-6)
    assert np.any(np.abs(f["force"][release] - 0.5 * fl) < 1e-6 * fl + 1e-6), "it must slip"
    assert f["force"][-1] == 0.0
    dd = np.diff(d)
    work_in = np.sum(0.5 * (f["force"][1:] + f["force"][:-1]) * dd * (dd > 0))
    work_out = -np.sum(0.5 * (f["force"][1:] + f["force"][:-1]) * dd * (dd < 0))
    print(f"work in {work_in / 1e3:.2f} kJ, out {work_out / 1e3:.2f} kJ")
    assert work_out < 0.75 * work_in


def test_speed_profile_stops_by_the_kinematics(tmp_path):
    # The shipped table: 40 m/s for 2 s, then 1.0 m/s^2 down to 0.5 m/s at 41.5 s. Through
    # fmpy (0.25 s steps, which do not fall on the 41.5 s row): v = 40 - (t - 2) on the ramp,
    # x = 80 + 40 (t - 2) - (t - 2)^2 / 2, x(41.5 s) = 879.875 m, then 0.5 m/s held.
    r = simulate_fmu(partner("SpeedProfile"), stop_time=45.0, output_interval=0.25,
                     validate=True)
    t, v, x, a = r["time"], r["speed_input"], r["x"], r["acceleration"]
    ramp = (t > 2.0) & (t < 41.5)
    np.testing.assert_allclose(v[ramp], 40.0 - (t[ramp] - 2.0), rtol=0, atol=1e-9)
    np.testing.assert_allclose(x[ramp], 80.0 + 40.0 * (t[ramp] - 2.0) - (t[ramp] - 2.0) ** 2 / 2,
                               rtol=1e-12, atol=1e-9)
    assert np.all(a[ramp] == -1.0)
    assert x[-1] == pytest.approx(879.875 + 0.5 * 3.5, abs=1e-9)
    # Against position (profile_axis = 2) with a table linear in x, dv/dt = g v: the speed
    # decays exponentially in time, v = 40 exp(-t / 15) for v = 40 - x / 15 (0..300 m).
    table = tmp_path / "linear_in_x.txt"
    table.write_text("0 40\n300 20\n")
    r = simulate_fmu(partner("SpeedProfile"), stop_time=10.0, output_interval=0.5,
                     start_values={"profile_file": str(table), "profile_axis": 2})
    np.testing.assert_allclose(r["speed_input"], 40.0 * np.exp(-r["time"] / 15.0), rtol=1e-12)
    np.testing.assert_allclose(r["x"], 600.0 * (1 - np.exp(-r["time"] / 15.0)), rtol=1e-12,
                               atol=1e-9)


def _dip_track(path):
    """A 7-column RailWagon track file, -30 .. 40 m: a 3 mm dip of the left rail over 4 m at
    x = 4 m, and a 2 mm lateral kink of both rails over 6 m at x = 10 m (1 - cos, C1)."""
    def bump(x, c, length, a):
        u = (x - c) / length
        return a * 0.5 * (1 + np.cos(2 * np.pi * u)) if abs(u) <= 0.5 else 0.0
    rows = []
    for x in np.arange(-30.0, 40.0 + 1e-9, 0.1):
        y = bump(x, 10.0, 6.0, 0.002)
        rows.append(f"{x:.2f},{-bump(x, 4.0, 4.0, 0.003):.12f},0,{y:.12f},{y:.12f},0,0")
    path.write_text("\n".join(rows) + "\n")
    return str(path)


def _fed_by_geometry(slave_factory, vrs, tmp_path, track, reference, steps=5000):
    """Peaks (max N, max |Q|) of RailWagon with `reference` parameters (A) and of RailWagon
    on ideal track fed by RailGeometry playing `track` (B), driven by B's wheel positions:
    each step the master predicts them at the step's end (track_x + V h, V the derivative)
    and gives B the line through the rail's value and rate there (value r - h r', derivative
    r', docs/coupling.md "Which line to give"), 1e-4 s steps at 40 m/s."""
    geo_fmu = partner("RailGeometry")
    geo_md = read_model_description(geo_fmu)
    geo_vr = {v.name: v.valueReference for v in geo_md.modelVariables}
    geo = make_slave(geo_md, extract(geo_fmu, str(tmp_path / "geo")), "geometry")
    speed, h = 40.0, 1e-4

    def wagon(name, **parameters):
        s = slave_factory(name)
        s.setReal([vrs["speed"], vrs["fade_in_length"]], [speed, 0.0])
        for k, v in parameters.items():
            setter = {str: s.setString, int: s.setInteger, float: s.setReal}[type(v)]
            setter([vrs[k]], [v])
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()
        s.exitInitializationMode()
        return s

    a = wagon("reference", **reference)
    b = slave_factory("fed")
    b.setInteger([vrs["grade"]], [0])
    b.setReal([vrs["speed"]], [speed])
    b.setupExperiment(startTime=0.0)
    b.enterInitializationMode()
    b.exitInitializationMode()
    geo.setString([geo_vr["track_file"]], [track])
    geo.setupExperiment(startTime=0.0)
    geo.enterInitializationMode()
    geo.exitInitializationMode()
    wheels = [(i, side) for i in range(1, 5) for side in ("left", "right")]
    x_out = [vrs[f"wheelset[{i}].track_x"] for i in range(1, 5)]
    x_in = [geo_vr[f"wheelset[{i}].track_x"] for i in range(1, 5)]
    geo_val = [geo_vr[f"wheelset[{i}].{s}.rail.{q}"] for q in ("z", "y") for i, s in wheels]
    geo_rate = [geo_vr[f"wheelset[{i}].{s}.rail.{q}_rate"] for q in ("z", "y") for i, s in wheels]
    fed = [vrs[f"wheelset[{i}].{s}.rail.{q}"] for q in ("z", "y") for i, s in wheels]
    n_vr = [vrs[f"wheelset[{i}].{s}.N"] for i, s in wheels]
    q_vr = [vrs[f"wheelset[{i}].{s}.Q"] for i, s in wheels]
    peaks = np.zeros((2, 2))
    for k in range(steps):
        t = k * h
        geo.setReal(x_in, [x + speed * h for x in b.getReal(x_out)])
        geo.setRealInputDerivatives(x_in, [1] * 4, [speed] * 4)
        r, rate = np.array(geo.getReal(geo_val)), np.array(geo.getReal(geo_rate))
        b.setReal(fed, list(r - h * rate))
        b.setRealInputDerivatives(fed, [1] * len(fed), list(rate))
        a.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        b.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        geo.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        for j, s in enumerate((a, b)):
            peaks[j, 0] = max(peaks[j, 0], max(s.getReal(n_vr)))
            peaks[j, 1] = max(peaks[j, 1], max(abs(q) for q in s.getReal(q_vr)))
    geo.terminate()
    geo.freeInstance()
    return peaks


def test_rail_geometry_fed_to_a_grade_0_wagon_is_the_wagon_on_that_track_file(
        slave_factory, vrs, tmp_path):
    # RailWagon A runs on a track file (its own cubic spline), B on ideal track fed by
    # RailGeometry on the same file (also a natural cubic spline): 0.5 s over the dip and the
    # kink, max N and max |Q| within 0.5 % (issue 13 item 5's bound; measured 1.5e-7, 2e-7).
    # The prediction misses a wheelset's own longitudinal motion x' h (um), which the
    # internal track follows.
    track = _dip_track(tmp_path / "dip.txt")
    peaks = _fed_by_geometry(slave_factory, vrs, tmp_path, track,
                             {"track_file": track, "fade_in_length": 0.0})
    e = np.abs(peaks[1] / peaks[0] - 1)
    print(f"max N {peaks[0, 0]:.2f} / {peaks[1, 0]:.2f} N ({e[0]:.1e}), "
          f"max |Q| {peaks[0, 1]:.2f} / {peaks[1, 1]:.2f} N ({e[1]:.1e})")
    assert peaks[0, 0] > 1.05 * 33080 and peaks[0, 1] > 100.0, "the defects must load the wheels"
    assert np.all(e < 0.005)


def test_railwagon_track_ends_quietly_when_its_reader_stops():
    # `railwagon-track ... | head` closes the pipe after a line: the writer must end with
    # exit code 0 and no panic (it panicked with "failed printing to stdout", code 101).
    # 1e6 rows (about 60 MB) cannot fit the pipe's buffer, so the write fails after the close.
    p = subprocess.Popen(["cargo", "run", "--quiet", "--bin", "railwagon-track", "--", "0",
                          "1000", "0.001"], cwd=REPO, stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE)
    first = p.stdout.readline()
    p.stdout.close()
    err = p.stderr.read()
    assert p.wait() == 0, err.decode()
    assert first.startswith(b"# RailWagon's track"), first
    assert b"panicked" not in err, err.decode()


def test_rail_geometry_plays_railwagons_own_psd_track(slave_factory, vrs, tmp_path):
    # RailWagon's synthetic track (grade 1, dissimilar, seed 1, 5 m fade-in) written by its
    # track module (src/bin/railwagon-track.rs, 1 cm rows: 14 on the shortest 0.14 m wave)
    # and played by RailGeometry into a grade-0 RailWagon, against RailWagon on grade 1
    # itself: 0.5 s at 40 m/s, a wheel lifts at 0.23 s. Max N and max |Q| within 0.5 %.
    out = tmp_path / "grade1.csv"
    with open(out, "w") as f:
        subprocess.run(["cargo", "run", "--quiet", "--bin", "railwagon-track", "--", "-25", "30",
                        "0.01", "grade=1", "rail_irregularity=2", "fade_in_length=5"],
                       cwd=REPO, stdout=f, check=True)
    peaks = _fed_by_geometry(slave_factory, vrs, tmp_path, str(out),
                             {"grade": 1, "rail_irregularity": 2, "fade_in_length": 5.0})
    e = np.abs(peaks[1] / peaks[0] - 1)
    print(f"max N {peaks[0, 0]:.2f} / {peaks[1, 0]:.2f} N ({e[0]:.1e}), "
          f"max |Q| {peaks[0, 1]:.2f} / {peaks[1, 1]:.2f} N ({e[1]:.1e})")
    assert np.all(e < 0.005)
