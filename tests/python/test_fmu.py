"""End-to-end checks of the packed FMU with fmpy (Reference-FMUs tests/test_targets.py style)."""

import os
import subprocess
import sys
import threading
import zipfile

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import fmi2Discard, fmi2LastSuccessfulTime, fmi2Terminated
from fmpy.validation import validate_fmu

from conftest import Messages, make_slave

VENV_BIN = os.path.dirname(sys.executable)


def test_validate_fmu_finds_no_problem(fmu_path):
    assert validate_fmu(fmu_path) == []


def test_fmutool_check_passes(fmu_path):
    fmutool = os.path.join(VENV_BIN, "fmutool")
    r = subprocess.run([fmutool, "-input", fmu_path, "-check"], capture_output=True, text=True)
    out = r.stdout + r.stderr
    assert r.returncode == 0, out
    assert "CRITICAL" not in out and "ERROR" not in out, out
    assert "No semantic error" in out, out


def test_fmu_layout(fmu_path):
    names = zipfile.ZipFile(fmu_path).namelist()
    assert "modelDescription.xml" in names
    assert "binaries/linux64/RailWagon.so" in names
    assert "documentation/index.html" in names
    assert any(n.startswith("resources/") for n in names)


def test_shared_library_needs_only_system_libraries(unzipdir):
    so = os.path.join(unzipdir, "binaries", "linux64", "RailWagon.so")
    out = subprocess.run(["ldd", so], capture_output=True, text=True, check=True).stdout
    allowed = ("linux-vdso", "libc.so", "libm.so", "libgcc_s.so", "libpthread.so", "libdl.so",
               "librt.so", "ld-linux")
    for line in out.strip().splitlines():
        name = line.split()[0]
        assert name.startswith(allowed) or "/ld-linux" in name, f"unexpected dependency: {line}"
        assert "not found" not in line, line


def test_simulate_fixed_step(fmu_path):
    # x = V t (the frame moves at V): 40 m/s over 5 s is 200 m.
    r = simulate_fmu(fmu_path, start_values={"speed": 40, "grade": 1}, stop_time=5,
                     output_interval=1e-3)
    assert len(r) == 5001
    assert r["time"][-1] == pytest.approx(5.0)
    np.testing.assert_allclose(r["x"], 40.0 * r["time"], rtol=1e-12, atol=1e-9)


def test_semi_hertzian_normal_contact_through_fmpy(fmu_path):
    # normal_contact = 2 (docs/contact.md): the static equilibrium carries P0 = 33.08 kN on
    # every wheel (26,980 kg x g / 8) and a short run stays finite with static-like loads.
    r = simulate_fmu(fmu_path, start_values={"normal_contact": 2}, stop_time=0.05,
                     output_interval=1e-2,
                     output=["wheelset[1].left.P", "wheelset[4].right.P", "max.unloading"])
    for name in ("wheelset[1].left.P", "wheelset[4].right.P"):
        assert r[name][0] == pytest.approx(33084.0, rel=1e-3)
        assert np.all(np.isfinite(r[name]))
    assert r["max.unloading"][-1] < 0.5


@pytest.mark.parametrize("normal_contact", [5, 6])
def test_parabolic_and_fine_strips_through_fmpy(fmu_path, normal_contact):
    # normal_contact = 5 (the parabolic strips) and 6 (strips of 0.05 mm, the converged
    # quadrature; docs/contact.md): the static equilibrium carries P0 = 33.08 kN on every
    # wheel (26,980 kg x g / 8), and a short run stays finite with static-like loads.
    r = simulate_fmu(fmu_path, start_values={"normal_contact": normal_contact},
                     stop_time=0.05, output_interval=1e-2,
                     output=["wheelset[1].left.P", "wheelset[4].right.P", "max.unloading"])
    for name in ("wheelset[1].left.P", "wheelset[4].right.P"):
        assert r[name][0] == pytest.approx(33084.0, rel=1e-3)
        assert np.all(np.isfinite(r[name]))
    assert r["max.unloading"][-1] < 0.5


def test_simulate_variable_step(md, unzipdir, vrs):
    # canHandleVariableCommunicationStepSize: arbitrary step sizes; x = V t at 25 m/s. On
    # grade 6 (dissimilar): this 30 s run is about the step sizes, and grade 1's flange
    # contacts can meet a jump of Hertz's deepest point that Newton cannot cross (since the
    # links' reactions moved to B's mount, issue 13, it does at t = 15.56 s: a correct
    # fmi2Discard naming the contact, not what this test checks).
    s = make_slave(md, unzipdir)
    s.setReal([vrs["speed"]], [25.0])
    s.setInteger([vrs["grade"]], [6])
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    t = 0.0
    for h in np.random.default_rng(7).uniform(1e-4, 0.3, 200):
        s.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        t += h
        assert s.getReal([vrs["x"]])[0] == pytest.approx(25.0 * t, rel=1e-12)
    s.terminate()
    s.freeInstance()


def test_simulate_fmu_shortens_the_last_step(fmu_path):
    # stop_time is not a multiple of output_interval: fmpy shortens the last step to
    # 0.005 s because the FMU declares canHandleVariableCommunicationStepSize.
    r = simulate_fmu(fmu_path, stop_time=0.055, output_interval=0.01,
                     start_values={"speed": 10.0})
    assert r["time"][-1] == pytest.approx(0.055)
    assert np.diff(r["time"])[-1] == pytest.approx(0.005)
    np.testing.assert_allclose(r["x"], 10.0 * r["time"], rtol=1e-12, atol=1e-12)


def _run(slave, vrs, t0, steps, h=0.01):
    xs = []
    t = t0
    for _ in range(steps):
        slave.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        t += h
        xs.append(slave.getReal([vrs["x"]])[0])
    return xs, t


def _init(slave, vrs, speed=40.0):
    slave.setReal([vrs["speed"]], [speed])
    slave.setupExperiment(startTime=0.0)
    slave.enterInitializationMode()
    slave.exitInitializationMode()


def test_fmu_state_and_serialization_continue_bit_identically(slave_factory, vrs):
    a = slave_factory("a")
    _init(a, vrs, 33.3)
    _, t = _run(a, vrs, 0.0, 17)
    state = a.getFMUstate()
    blob = a.serializeFMUstate(state)
    reference, _ = _run(a, vrs, t, 50)

    a.setFMUstate(state)
    again, _ = _run(a, vrs, t, 50)
    assert [x.hex() for x in again] == [x.hex() for x in reference]

    b = slave_factory("b")
    b.setupExperiment(startTime=0.0)
    b.enterInitializationMode()
    b.exitInitializationMode()
    restored = b.deSerializeFMUstate(blob)
    b.setFMUstate(restored)
    assert b.getReal([vrs["speed"]])[0] == 33.3
    other, _ = _run(b, vrs, t, 50)
    assert [x.hex() for x in other] == [x.hex() for x in reference]
    a.freeFMUstate(state)
    b.freeFMUstate(restored)

    # Garbage is refused with fmi2Error.
    bad = bytearray(blob)
    bad[len(bad) // 2] ^= 0xFF
    with pytest.raises(FMICallException):
        b.deSerializeFMUstate(bytes(bad))


def test_two_instances_in_two_threads_match_serial_runs(md, unzipdir, vrs):
    def run(speed, out, key):
        s = make_slave(md, unzipdir, name=f"thread{key}")
        _init(s, vrs, speed)
        out[key], _ = _run(s, vrs, 0.0, 2000, h=1e-3)
        s.terminate()
        s.freeInstance()

    serial = {}
    run(10.0, serial, 0)
    run(70.0, serial, 1)
    parallel = {}
    threads = [threading.Thread(target=run, args=(v, parallel, k)) for k, v in ((0, 10.0), (1, 70.0))]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    assert parallel == serial


def test_reset_and_rerun_reproduces_the_first_run(slave_factory, vrs):
    s = slave_factory()
    _init(s, vrs, 55.0)
    first, _ = _run(s, vrs, 0.0, 100)
    s.reset()
    _init(s, vrs, 55.0)
    second, _ = _run(s, vrs, 0.0, 100)
    assert first == second


def _rss_kib():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") // 1024


def test_1000_instantiate_free_cycles_do_not_grow_memory(md, unzipdir, vrs):
    s = make_slave(md, unzipdir)
    s.fmi2FreeInstance(s.component)

    def cycle():
        s.instantiate()
        _init(s, vrs)
        s.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.01)
        state = s.getFMUstate()
        s.freeFMUstate(state)
        s.fmi2FreeInstance(s.component)

    for _ in range(100):  # warm-up: allocator pools, lazy statics
        cycle()
    before = _rss_kib()
    for _ in range(1000):
        cycle()
    growth = _rss_kib() - before
    s.freeLibrary()
    # An instance is a few hundred bytes; a leak of one per cycle would already show as
    # hundreds of KiB. 1 MiB of slack for the Python side.
    assert growth < 1024, f"RSS grew by {growth} KiB over 1000 cycles"


def _rail_drop_track(directory):
    """A measured track whose right rail drops 0.3 m (ten flange heights) between x = 2 and
    2.5 m: the leading right wheel physically derails there, at about t = 0.05 s at 40 m/s."""
    path = os.path.join(str(directory), "rail_drop.csv")
    with open(path, "w") as f:
        f.write("x,left_z,right_z\n")
        for k in range(2001):
            x = -40.0 + 0.05 * k
            f.write(f"{x},0,{-0.3 * min(max((x - 2.0) / 0.5, 0.0), 1.0)}\n")
    return path


def test_discard_reports_terminated_and_last_successful_time(slave_factory, vrs, tmp_path):
    # A physical derailment ends the step with fmi2Discard at the last good time (issue 6).
    msgs = Messages()
    s = slave_factory(messages=msgs)
    s.setString([vrs["track_file"]], [_rail_drop_track(tmp_path)])
    s.setReal([vrs["fade_in_length"]], [0.0])
    _init(s, vrs)
    s.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.02)
    with pytest.raises(FMICallException) as e:
        s.doStep(currentCommunicationPoint=0.02, communicationStepSize=0.5)
    assert e.value.status == fmi2Discard
    assert s.getBooleanStatus(fmi2Terminated)
    t = s.getRealStatus(fmi2LastSuccessfulTime)
    assert 0.04 < t < 0.07
    # The outputs keep their last valid values.
    assert s.getReal([vrs["x"]])[0] == pytest.approx(40.0 * t, rel=1e-12)
    assert s.getBoolean([vrs["derailed"]]) == [True]
    assert "derailed" in msgs.text()
    s.terminate()


def test_simulate_fmu_stops_cleanly_on_discard(fmu_path, tmp_path):
    # fmpy asks fmi2Terminated and fmi2LastSuccessfulTime after fmi2Discard, then stops.
    r = simulate_fmu(fmu_path, stop_time=1.0, output_interval=0.01,
                     start_values={"track_file": _rail_drop_track(tmp_path), "fade_in_length": 0.0})
    assert 0.04 < r["time"][-1] < 0.08
    assert r["derailed"][-1]
    assert np.all(np.isfinite(r["wheelset[1].right.N"]))


def test_out_of_range_parameter_is_refused_with_a_message(slave_factory, vrs):
    msgs = Messages()
    s = slave_factory(messages=msgs)
    with pytest.raises(FMICallException):
        s.setReal([vrs["speed"]], [-2.0])
    text = msgs.text()
    assert "speed" in text and "-2" in text and "allowed" in text, text
    s.reset()
    with pytest.raises(FMICallException):
        s.setInteger([vrs["rail_irregularity"]], [4])
    assert "rail_irregularity = 4" in msgs.text()


def test_wrong_guid_is_refused_with_a_reason(md, unzipdir):
    from fmpy.fmi2 import FMU2Slave
    msgs = Messages()
    s = FMU2Slave(guid="{00000000-0000-0000-0000-000000000000}", unzipDirectory=unzipdir,
                  modelIdentifier="RailWagon", instanceName="bad")
    with pytest.raises(Exception):
        s.instantiate(callbacks=msgs.callbacks)
    assert "fmuGUID" in msgs.text()
    s.freeLibrary()


def test_resource_uri_with_percent_escapes(md, tmp_path, fmu_path):
    # A folder name with a space reaches the FMU as %20 (pathlib.as_uri) and must work.
    from fmpy import extract
    d = extract(fmu_path, str(tmp_path / "dir with space"))
    s = make_slave(md, d)
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    s.terminate()
    s.freeInstance()


FMI2_CS_FUNCTIONS = """
fmi2GetTypesPlatform fmi2GetVersion fmi2SetDebugLogging fmi2Instantiate fmi2FreeInstance
fmi2SetupExperiment fmi2EnterInitializationMode fmi2ExitInitializationMode fmi2Terminate fmi2Reset
fmi2GetReal fmi2GetInteger fmi2GetBoolean fmi2GetString fmi2SetReal fmi2SetInteger fmi2SetBoolean
fmi2SetString fmi2GetFMUstate fmi2SetFMUstate fmi2FreeFMUstate fmi2SerializedFMUstateSize
fmi2SerializeFMUstate fmi2DeSerializeFMUstate fmi2GetDirectionalDerivative
fmi2SetRealInputDerivatives fmi2GetRealOutputDerivatives fmi2DoStep fmi2CancelStep fmi2GetStatus
fmi2GetRealStatus fmi2GetIntegerStatus fmi2GetBooleanStatus fmi2GetStringStatus
""".split()


def test_every_fmi2_cs_function_is_exported(unzipdir):
    # FMI 2.0 section 4.2: the complete Co-Simulation API, 34 functions.
    import ctypes
    so = ctypes.CDLL(os.path.join(unzipdir, "binaries", "linux64", "RailWagon.so"))
    missing = [f for f in FMI2_CS_FUNCTIONS if not hasattr(so, f)]
    assert len(FMI2_CS_FUNCTIONS) == 34 and missing == []


def test_outputs_are_correct_in_initialization_mode(slave_factory, vrs):
    # x = V (t - t0): 0 during initialisation, whatever the speed; 30 m/s * 0.5 s = 15 m.
    s = slave_factory()
    s.setupExperiment(startTime=2.0)
    s.enterInitializationMode()
    assert s.getReal([vrs["x"]]) == [0.0]
    s.setReal([vrs["speed"]], [30.0])
    assert s.getReal([vrs["x"]]) == [0.0]
    s.exitInitializationMode()
    s.doStep(currentCommunicationPoint=2.0, communicationStepSize=0.5)
    assert s.getReal([vrs["x"]]) == [15.0]
    assert s.getRealStatus(fmi2LastSuccessfulTime) == 2.5


def test_after_a_failed_step_the_outputs_are_those_of_the_last_successful_time(
        slave_factory, vrs, md, tmp_path):
    # Issue 13 item 8: a step that fails inside a communication step leaves every output at
    # fmi2LastSuccessfulTime, not at the communication point. Provoked reproducibly by a
    # level track file that ends at x = 2 m (the model refuses to roll the leading wheel off
    # it, before the internal step that would): one 0.1 s step from 0.02 s fails at the
    # internal step to 0.0501 s, the last good time is 0.05 s (x = 40 m/s x 0.05 s = 2 m).
    # Every Real and Boolean output must equal, bit for bit, those of a fresh run stepped
    # exactly to that time (the same internal steps).
    track = tmp_path / "ends_at_2_m.csv"
    track.write_text("".join(f"{k / 10:.1f},0,0\n" for k in range(-250, 21)))
    reals = [v.valueReference for v in md.modelVariables
             if v.causality == "output" and v.type == "Real"]
    bools = [v.valueReference for v in md.modelVariables
             if v.causality == "output" and v.type == "Boolean"]

    def run(name):
        s = slave_factory(name)
        s.setString([vrs["track_file"]], [str(track)])
        s.setReal([vrs["fade_in_length"]], [0.0])
        _init(s, vrs)
        s.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.02)
        return s

    failed = run("failed")
    with pytest.raises(FMICallException) as e:
        failed.doStep(currentCommunicationPoint=0.02, communicationStepSize=0.1)
    assert e.value.status == fmi2Discard
    t = failed.getRealStatus(fmi2LastSuccessfulTime)
    assert abs(t - 0.05) < 1e-12, t
    assert failed.getReal([vrs["x"]])[0] == pytest.approx(40.0 * t, rel=1e-12)
    fresh = run("fresh")
    fresh.doStep(currentCommunicationPoint=0.02, communicationStepSize=t - 0.02)
    assert failed.getReal(reals) == fresh.getReal(reals)
    assert failed.getBoolean(bools) == fresh.getBoolean(bools)
