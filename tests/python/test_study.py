"""The safe-speed study package (python/railwagon, docs/safe-speed.md): bisection, criterion
sets, the FMU runner, the resumable store, determinism across workers, a tiny study through
Dask and its figures. Timings are printed by `railwagon bench`, never asserted here."""

import math
import os
import signal
import sqlite3
import subprocess
import sys
import time

import pytest

from railwagon import criteria
from railwagon.cli import main as cli
from railwagon.fmu import Runner
from railwagon.search import bisect
from railwagon.store import RESULT, Store
from railwagon.study import StudyConfig, evaluate, run_study

from test_fmu import _rail_drop_track

RAILWAGON = os.path.join(os.path.dirname(sys.executable), "railwagon")
TIMING = {"init_time", "fmu_time", "fmu_cpu", "task_time", "task_cpu", "worker", "finished"}


# --- bisection on synthetic verdicts (no FMU)

@pytest.mark.parametrize("limit", [5.3, 37.0, 63.2, 149.4])
def test_bisection_brackets_a_monotone_limit_within_the_tolerance(limit):
    probes = []

    def verdict(v):
        probes.append(v)
        return v > limit

    r = bisect(verdict, lo=5.0, hi=150.0, tol=1.0, checks=2)
    assert r.censored == ""
    # The bracket: the safe end is safe, the unsafe end unsafe, at most tol apart.
    assert r.safe <= limit < r.unsafe and r.unsafe - r.safe <= 1.0
    assert r.nonmonotone == []
    # 150 first, then ceil(log2(145 / 1)) = 8 halvings, then the checks that fit above lo.
    assert probes[0] == 150.0
    assert len(probes) <= 1 + 8 + 1 + 2
    assert [v for v, _ in r.probes] == probes


def test_bisection_censored_at_both_ends():
    above = bisect(lambda v: False, lo=5.0, hi=150.0, tol=1.0)
    assert (above.safe, above.unsafe, above.censored) == (150.0, None, "above")
    assert len(above.probes) == 1
    below = bisect(lambda v: True, lo=5.0, hi=150.0, tol=1.0)
    assert below.censored == "below" and below.safe == 5.0
    # hi, the halvings down to lo, then lo itself.
    assert below.probes[-1] == (5.0, True)


def test_bisection_reports_a_non_monotone_verdict():
    tol = 1.0
    monotone = bisect(lambda v: v > 80.0, tol=tol, checks=2)
    pocket = monotone.safe - tol  # the first check speed: unsafe in a narrow pocket
    r = bisect(lambda v: v > 80.0 or abs(v - pocket) < 0.01, tol=tol, checks=2)
    assert r.safe == monotone.safe  # the bisection itself never probed the pocket
    assert r.nonmonotone == [pocket]


def test_bisection_is_a_pure_function_of_the_verdicts():
    f = lambda v: math.sin(v / 7.0) > 0.3 or v > 90  # noqa: E731 (non-monotone on purpose)
    a, b = bisect(f, tol=0.5, checks=3), bisect(f, tol=0.5, checks=3)
    assert a == b


def test_criterion_sets_follow_the_paper():
    row = {"status": "ok", "rail": 1, "max_unloading": 0.3, **{c: 0 for c in criteria.CRITERIA}}
    assert not criteria.unsafe(row, "paper")
    # Eq. 4 as printed: dP/P0 >= 0.6 (docs/assessment.md, British unloading branch).
    assert criteria.unsafe({**row, "max_unloading": 0.6}, "paper")
    # Eq. 5 (Japanese) belongs to the paper's set on dissimilar rails only (section 7.2).
    assert not criteria.unsafe({**row, "japanese": 1}, "paper")
    assert criteria.unsafe({**row, "rail": 2, "japanese": 1}, "paper")
    assert criteria.unsafe({**row, "nadal": 1}, "nadal") and not criteria.unsafe({**row, "nadal": 1}, "china")
    # A physical derailment is unsafe for every set.
    assert all(criteria.unsafe({**row, "status": "derailed"}, s) for s in criteria.SETS)



def test_a_trip_below_the_bisection_limit_gives_the_conservative_limit():
    # A synthetic cell whose Nadal verdict is unsafe above 60 m/s and in a pocket at 30-32 m/s
    # that the bisection (150, 77.5, 41.25, ...) never probes; a grid run at 31 m/s finds it.
    # The bisection's limit stays near 60, the conservative limit is the highest tested speed
    # with no trip at or below it: 20 m/s (the other grid run), the first trip 31 m/s. The paper's
    # set (unloading above 80 m/s) is monotone: its conservative limit is the bisection's.
    from railwagon.report import aggregate, criteria_table, differs, safe_speed_table
    from railwagon.study import Search
    cfg = StudyConfig(grades=[1], rails=[2], seeds=[1], sets=["paper", "nadal"], tol=1.0, checks=2)
    model, cell = "synthetic", (1, 2, 1)

    def row(v):
        return {"speed": v, "grade": 1, "rail": 2, "seed": 1, "status": "ok", "complete": 1,
                "max_unloading": 0.7 if v > 80 else 0.1,
                **{c: 0 for c in criteria.CRITERIA}, "nadal": int(v > 60 or 30 <= v <= 32)}

    index = {cfg.key(model, *cell, v): row(v) for v in (20.0, 31.0)}
    for cset in cfg.sets:
        search = Search(cell, cset, cfg)
        while not search.done:
            index[cfg.key(model, *cell, search.speed)] = row(search.speed)
            search.send(criteria.unsafe(row(search.speed), cset))
    res = evaluate(cfg, index, model)
    nadal, paper = res[(*cell, "nadal")], res[(*cell, "paper")]
    assert 59.0 <= nadal.safe <= 60.0 and 31.0 in nadal.nonmonotone
    assert (nadal.first_trip, nadal.tested_safe) == (31.0, 20.0)
    assert (paper.first_trip, paper.tested_safe) == (paper.unsafe, paper.safe)
    assert 79.0 <= paper.safe <= 80.0
    agg = aggregate(cfg, index, model)
    assert agg[(1, 2, "nadal")]["tested"]["median"] == 20.0
    assert differs(cfg, agg, "nadal") and not differs(cfg, agg, "paper")
    assert f"{nadal.safe:.1f} (20.0)" in "\n".join(criteria_table(cfg, agg))
    assert "| 1 | 15 (6.7) | 20.0 |" in "\n".join(safe_speed_table(cfg, agg, "nadal", tested=True))

# --- the FMU runner

def test_runner_records_a_derailment_as_a_result_and_reuses_its_instance(fmu_path, tmp_path):
    r = Runner(fmu_path)
    short = dict(grade=1, rail=2, seed=3, distance=20.0, fade_in=10.0)
    fresh = r.run(speed=60.0, **short)
    # The rail-drop track of test_fmu: the leading right wheel derails at about t = 0.05 s.
    d = r.run(speed=40.0, grade=1, rail=2, seed=1, distance=5.0, fade_in=0.0,
              extra={"track_file": _rail_drop_track(tmp_path)})
    assert d["status"] == "derailed"
    assert d["wheel"] == "wheelset 1 right"
    assert 0.04 < d["t_end"] < 0.07
    assert "derailed" in d["message"]
    # The same instance after fmi2Reset (and a Discard) reproduces the first run bit for bit.
    again = r.run(speed=60.0, **short)
    assert {k: v for k, v in again.items() if k not in TIMING} == \
        {k: v for k, v in fresh.items() if k not in TIMING}
    assert fresh["status"] == "ok" and fresh["t_end"] == pytest.approx(30.0 / 60.0)


def test_runner_stops_once_its_criteria_are_decided_and_only_then(fmu_path):
    r = Runner(fmu_path)
    # Grade 1 dissimilar at 77.5 m/s, seed 1: the British criterion trips at about 0.24 s and no
    # North American one within the 1.9 s (the quick study's stored probe at this speed).
    case = dict(speed=77.5, grade=1, rail=2, seed=1, distance=100.0, fade_in=50.0)
    full = r.run(**case)
    assert full["complete"] == 1 and full["british"] == 1 and full["north_america"] == 0
    stopped = r.run(**case, stop_when=[["british"]])
    assert stopped["complete"] == 0 and stopped["status"] == "ok"
    # It stopped at the first communication point after the trip, with the same trip time.
    assert stopped["t_british"] == full["t_british"]
    assert stopped["t_end"] == pytest.approx(full["t_british"], abs=1e-9)
    assert stopped["x_end"] < 0.2 * (case["distance"] + case["fade_in"])
    # Its maxima are those of the full run's first part: lower bounds of the full run's.
    for key in ("max_qp", "max_unloading", "max_body_az", "max_body_ay", "max_sum_qp"):
        assert stopped[key] <= full[key], key
    # Every verdict it found is the full run's (the verdicts latch).
    for c in ("nadal", "weinstock", "british", "japanese", "china", "north_america"):
        assert stopped[c] <= full[c] and (not stopped[c] or stopped["t_" + c] == full["t_" + c]), c
    # A group that never trips, or one of two groups that does not, lets the run go to the end,
    # bit for bit the full run.
    for groups in ([["north_america"]], [["british"], ["north_america"]]):
        whole = r.run(**case, stop_when=groups)
        assert {k: v for k, v in whole.items() if k not in TIMING} == \
            {k: v for k, v in full.items() if k not in TIMING}, groups
    # `unloading` (eq. 4 as printed, from the running maximum) is a criterion of its own.
    unl = r.run(**case, stop_when=[["unloading", "japanese"]])
    assert unl["complete"] == 0 and unl["max_unloading"] >= criteria.UNLOADING_LIMIT


def test_a_probe_stopped_early_answers_only_the_sets_it_decided():
    row = {"status": "ok", "rail": 2, "max_unloading": 0.2, "nadal": 1, "weinstock": 0, "british": 0,
           "japanese": 0, "china": 1, "north_america": 0, "complete": 0}
    assert criteria.unsafe(row, "nadal") is True and criteria.unsafe(row, "china") is True
    assert criteria.unsafe(row, "japanese") is None and criteria.unsafe(row, "paper") is None
    assert criteria.unsafe({**row, "complete": 1}, "japanese") is False
    assert criteria.unsafe({**row, "complete": None}, "japanese") is False  # rows stored before
    assert criteria.unsafe({**row, "status": "derailed"}, "japanese") is True
    assert criteria.stop_groups(["paper", "nadal"], 2) == [["unloading", "japanese"], ["nadal"]]
    assert criteria.stop_groups(["paper"], 1) == [["unloading"]]


# --- the store, the driver, Dask

def _tiny_study_args(out, *more):
    return ["study", "--out", str(out), "--grades", "1,6", "--rails", "1,2", "--seeds", "1",
            "--speeds", "40,90", "--no-bisection", "--distance", "50", "--no-progress", *more]


def test_tiny_study_end_to_end_through_dask_and_its_figures(fmu_path, tmp_path):
    out = tmp_path / "tiny"
    assert cli(_tiny_study_args(out, "--fmu", fmu_path, "--workers", "2")) == 0
    runs = Store(out / "study.sqlite").runs()
    assert len(runs) == 8 and all(r["status"] == "ok" for r in runs)
    by = {(r["grade"], r["rail"], r["speed"]): r for r in runs}
    for g in (1, 6):
        for v in (40.0, 90.0):
            # Similar rails excite no lateral motion (docs/study.md, finding 1): the car body's
            # lateral acceleration stays at round-off. (Q/P is no measure of it on the cycles/m
            # default track: grade 1 at 90 m/s lifts a wheel, and the static Q over a vanishing
            # P reached 0.07.) Dissimilar rails raise Q/P above the similar case.
            assert by[(g, 1, v)]["max_body_ay"] < 1e-6, by[(g, 1, v)]
            assert by[(g, 2, v)]["max_qp"] > by[(g, 1, v)]["max_qp"]
    for v in (40.0, 90.0):
        # Same seed, same phases: the unloading scales about as sqrt(A_v), so the rougher grade 1
        # unloads more than grade 6 (docs/study.md, finding 1; Table 2's A_v falls with grade).
        assert by[(1, 1, v)]["max_unloading"] > by[(6, 1, v)]["max_unloading"]
    names = ["fig09_unloading_similar.png", "fig10_body_az_similar.png", "fig13_unloading_dissimilar.png",
             "fig14_qp_dissimilar.png", "fig15_safe_speed.png", "fig16_body_az_dissimilar.png",
             "fig17_body_ay_dissimilar.png"]
    for n in names:
        assert (out / n).stat().st_size > 5000, n
    # The figures and report regenerate from the store alone.
    for n in names:
        (out / n).unlink()
    finished = [r["finished"] for r in runs]
    assert cli(["report", "--out", str(out)]) == 0
    assert all((out / n).is_file() for n in names)
    assert [r["finished"] for r in Store(out / "study.sqlite").runs()] == finished
    assert "FRA" in (out / "report.md").read_text()


def _comparable(runs):
    return [{k: v for k, v in r.items() if k not in TIMING} for r in runs]


def test_bisection_study_is_deterministic_with_1_and_2_workers_and_an_existing_cluster(fmu_path, tmp_path):
    cfg = StudyConfig(grades=[1], rails=[2], seeds=[1, 2], distance=30.0, fade_in=20.0, tol=24.0,
                      checks=1, sets=["paper", "nadal", "unloading"])
    results = []
    for n in (1, 2):
        store = Store(tmp_path / f"w{n}.sqlite")
        if n == 1:
            s = run_study(cfg, store, fmu_path, workers=1, progress=False)
        else:
            # Two workers of an existing cluster, reached by its address as --scheduler does.
            from dask.distributed import LocalCluster
            with LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=None) as cluster:
                s = run_study(cfg, store, fmu_path, scheduler=cluster.scheduler_address, progress=False)
        assert s.ran > 0 and s.failed == 0
        runs = store.runs()
        res = evaluate(cfg, store.index(), runs[0]["model"])
        assert all(v is not None for v in res.values())
        results.append((_comparable(runs), res))
    assert results[0] == results[1]
    # A second invocation finds everything in the store and runs nothing.
    again = run_study(cfg, Store(tmp_path / "w2.sqlite"), fmu_path, workers=1, progress=False)
    assert again.ran == 0 and again.stored_before == len(results[1][0])
    # Probes that stopped once every set was decided give the safe speeds of complete runs.
    runs, res = results[0]
    assert any(r["complete"] == 0 for r in runs), "no probe stopped early: the test shows nothing"
    whole = Store(tmp_path / "whole.sqlite")
    cfg_whole = StudyConfig(**{**cfg.__dict__, "stop_early": False})
    run_study(cfg_whole, whole, fmu_path, workers=2, progress=False)
    assert all(r["complete"] == 1 for r in whole.runs())
    assert evaluate(cfg, whole.index(), runs[0]["model"]) == res
    # A study with one more set reruns whole the probes that did not decide it, and agrees with
    # the complete runs' answer.
    more = StudyConfig(**{**cfg.__dict__, "sets": cfg.sets + ["north_america"]})
    run_study(more, Store(tmp_path / "w1.sqlite"), fmu_path, workers=2, progress=False)
    run_study(StudyConfig(**{**more.__dict__, "stop_early": False}), whole, fmu_path, workers=2,
              progress=False)
    model = runs[0]["model"]

    def found(index):  # the non-monotone scan of other stored runs sees what each store holds
        return {k: (v.safe, v.unsafe, v.censored, v.probes) for k, v in evaluate(more, index, model).items()}

    assert found(Store(tmp_path / "w1.sqlite").index()) == found(whole.index())


def test_store_resumes_after_the_study_is_killed(fmu_path, tmp_path):
    out = tmp_path / "killed"
    speeds = ",".join(str(v) for v in range(40, 90, 5))  # 10 runs of 15 m
    args = [RAILWAGON, "study", "--out", str(out), "--grades", "1", "--rails", "2", "--seeds", "1",
            "--speeds", speeds, "--no-bisection", "--distance", "10", "--fade-in", "5",
            "--workers", "1", "--no-progress", "--no-report", "--fmu", fmu_path]
    p = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, start_new_session=True)
    db = out / "study.sqlite"
    done = 0
    deadline = time.time() + 120
    while time.time() < deadline and p.poll() is None:
        time.sleep(0.05)
        if db.is_file():
            try:
                with sqlite3.connect(db, timeout=1) as c:
                    done = c.execute("SELECT COUNT(*) FROM runs").fetchone()[0]
            except sqlite3.OperationalError:
                continue
            if done >= 3:
                break
    assert p.poll() is None, "the study finished before it could be killed: " + p.stdout.read().decode()
    os.killpg(p.pid, signal.SIGKILL)  # the driver and its Dask workers, mid-study
    p.wait()
    with sqlite3.connect(db) as c:
        assert c.execute("PRAGMA integrity_check").fetchone()[0] == "ok"
        rows = c.execute("SELECT * FROM runs").fetchall()
    assert 3 <= len(rows) < 10
    # No half record: every result field of every row is there.
    must = {"status", "t_end", "max_qp", "max_unloading", "nadal", "japanese", "fmu_time"}
    cols = [c for c, _ in RESULT]
    for row in rows:
        values = dict(zip(["model", "grade", "rail", "seed", "speed", "distance", "fade_in", "extra"] + cols, row))
        assert all(values[k] is not None for k in must), values
    before = len(rows)
    r = subprocess.run(args, capture_output=True, text=True, timeout=900)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "stored before" in r.stdout
    now = int(r.stdout.split(": ")[1].split(" runs now")[0])
    stored_before = int(r.stdout.split("runs now, ")[1].split(" stored before")[0])
    assert stored_before >= before and now + stored_before == 10
    assert len(Store(db).runs()) == 10


def test_dry_run_lists_the_runs_and_runs_nothing(fmu_path, tmp_path, capsys):
    out = tmp_path / "dry"
    assert cli(_tiny_study_args(out, "--fmu", fmu_path, "--dry-run")) == 0
    text = capsys.readouterr().out
    assert text.count("to run") >= 8 and "grade 6 dissimilar" in text
    assert Store(out / "study.sqlite").runs() == []
