"""railwagon: the command line of the RailWagon study (docs/safe-speed.md).

  railwagon study  [options]    safe speed per grade and rail case: bisection, seeds, Dask, store
  railwagon quick  [options]    the quick study: one seed, 500 m, bisection to 2 m/s (the main job)
  railwagon report [--out DIR]  tables, figures and report.md from the store, nothing rerun
  railwagon run    [speed grade rail distance outdir]   one run with its report and plots
  railwagon bench               parallel efficiency 1 vs 2 workers, harness overhead per run
"""

import argparse
import os
import pathlib
import sys
import time

from . import criteria


def default_fmu():
    env = os.environ.get("RAILWAGON_FMU")
    if env:
        return env
    here = pathlib.Path(__file__).resolve().parents[2]
    target = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", here / "target"))
    return str(target / "fmu" / "RailWagon.fmu")


def _ints(text):
    """'1-6' or '1,3,5' -> list of ints."""
    out = []
    for part in str(text).split(","):
        if "-" in part[1:]:
            a, b = part.split("-", 1)
            out += list(range(int(a), int(b) + 1))
        elif part:
            out.append(int(part))
    return out


def _floats(text):
    return [float(v) for v in str(text).split(",") if v]


def _value(text):
    for conv in (int, float):
        try:
            return conv(text)
        except ValueError:
            pass
    return text


# The quick study answers the paper's question (its safe-speed table) and nothing else, so that
# its probes stop at the paper's criteria; the full study also bisects every criterion alone.
QUICK = {"seeds": "1", "distance": 500.0, "tol": 2.0, "checks": 1, "sets": "paper"}
FULL = {"seeds": "1-10", "distance": 1000.0, "tol": 1.0, "checks": 2, "sets": ",".join(criteria.SETS)}


def _study_args(p, defaults):
    p.add_argument("--out", default=None, help="output folder: store study.sqlite, figures, report.md")
    p.add_argument("--fmu", default=default_fmu(), help="the packed FMU (default %(default)s)")
    p.add_argument("--grades", default="1-6", help="grades, e.g. 1-6 or 1,4 (default %(default)s)")
    p.add_argument("--rails", default="1,2", help="1 similar, 2 dissimilar (default %(default)s)")
    p.add_argument("--seeds", default=defaults["seeds"], help="seeds, e.g. 1-10 (default %(default)s)")
    p.add_argument("--distance", type=float, default=defaults["distance"],
                   help="run length after the fade-in, m (default %(default)s)")
    p.add_argument("--fade-in", type=float, default=50.0, help="fade-in length, m (default %(default)s)")
    p.add_argument("--lo", type=float, default=5.0, help="lowest speed, m/s (default %(default)s)")
    p.add_argument("--hi", type=float, default=150.0, help="highest speed, m/s (default %(default)s)")
    p.add_argument("--tol", type=float, default=defaults["tol"],
                   help="bisection resolution, m/s (default %(default)s)")
    p.add_argument("--checks", type=int, default=defaults["checks"],
                   help="speeds tested below each limit for monotonicity (default %(default)s)")
    p.add_argument("--sets", default=defaults["sets"],
                   help=f"criterion sets, of {','.join(criteria.SETS)} (default %(default)s)")
    p.add_argument("--speeds", default="", help="a fixed speed grid, m/s, e.g. 20,40,60 (runs every one)")
    p.add_argument("--grid-seeds", default="", help="seeds of the --speeds grid (default: every seed)")
    p.add_argument("--no-bisection", action="store_true", help="only the --speeds grid")
    p.add_argument("--complete-runs", action="store_true",
                   help="run every probe its whole distance (default: a probe stops once every "
                        "criterion set is decided at its speed)")
    p.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                   help="another FMU start value, e.g. --set rail_lateral_stiffness=3e7")
    p.add_argument("--workers", type=int, default=None, help="LocalCluster workers (default: cores)")
    p.add_argument("--scheduler", default=None, help="an existing Dask scheduler, tcp://host:8786")
    p.add_argument("--dry-run", action="store_true", help="list the runs, run nothing")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument("--no-report", action="store_true", help="no figures and report.md at the end")


def _config(a):
    from .study import StudyConfig

    sets = [s for s in a.sets.split(",") if s]
    for s in sets:
        if s not in criteria.SETS:
            raise SystemExit(f"unknown criterion set {s!r}; known: {', '.join(criteria.SETS)}")
    extra = {}
    for item in a.set:
        name, _, value = item.partition("=")
        extra[name] = _value(value)
    return StudyConfig(grades=_ints(a.grades), rails=_ints(a.rails), seeds=_ints(a.seeds),
                       distance=a.distance, fade_in=a.fade_in, lo=a.lo, hi=a.hi, tol=a.tol,
                       checks=a.checks, sets=sets, speeds=_floats(a.speeds), grid_seeds=_ints(a.grid_seeds),
                       bisection=not a.no_bisection, extra=extra, stop_early=not a.complete_runs)


def cmd_study(a, quick=False):
    from .fmu import fmu_hash
    from .report import differs, mean_ratio, report, safe_speed_table
    from .store import Store
    from .study import RAIL_NAMES, plan, run_study

    cfg = _config(a)
    out = pathlib.Path(a.out or ("out/quick" if quick else "out/study"))
    if not os.path.isfile(a.fmu):
        raise SystemExit(f"{a.fmu} is missing: pack it first (cargo run --release -p fmu-pack)")
    out.mkdir(parents=True, exist_ok=True)
    store = Store(out / "study.sqlite")
    model = fmu_hash(a.fmu)
    if a.dry_run:
        print("\n".join(plan(cfg, store, model)))
        return 0
    others = [m for m in store.models() if m != model]
    if others:
        print(f"note: the store also holds runs of other FMU builds ({', '.join(others)}); they are "
              f"kept and ignored (this build is {model})", file=sys.stderr)
    t0, cpu0 = time.perf_counter(), time.process_time()
    s = run_study(cfg, store, a.fmu, scheduler=a.scheduler, workers=a.workers,
                  progress=not a.no_progress, name=out.name)
    driver_cpu = time.process_time() - cpu0
    lines = [f"RailWagon safe-speed study in {out}: {s.ran} runs now, {s.stored_before} stored before, "
             f"{s.failed} failed, {s.derailed} physical derailments, {s.stalled} integration failures"]
    if s.ran:
        lines.append(f"  wall {s.wall:.1f} s, CPU {s.task_cpu + driver_cpu:.1f} s (workers {s.task_cpu:.1f} s, "
                     f"driver {driver_cpu:.1f} s), {s.simulated:.0f} s simulated, "
                     f"{s.fmu_time / max(s.task_time, 1e-9) * 100:.1f} % of the workers' task time inside the FMU")
    if s.interrupted:
        lines.append("  interrupted: every finished run is in the store; the same command resumes")
        print("\n".join(lines))
        return 130
    if s.failed:
        lines.append("  failed runs are listed in the store's `failures` table; rerun to retry them")
    print("\n".join(lines))
    if a.no_report:
        return 0 if not s.failed else 1
    timing = [f"Last invocation: {s.ran} runs in {s.wall:.0f} s wall, {s.task_cpu + driver_cpu:.0f} s CPU."] \
        if s.ran else []
    _, paths, agg = report(cfg, store, model, str(out), timing)
    print()
    print("Safe speed (m/s), the paper's criteria: eq. 4 on similar rails, eqs. 4 and 5 on dissimilar")
    print("\n".join(safe_speed_table(cfg, agg)))
    for r in cfg.rails:
        m, n = mean_ratio(cfg, agg, r)
        if m is not None:
            print(f"mean FRA / simulated, {RAIL_NAMES[r]}: {m:.2f} over {n} grade(s) (the paper: about 0.75)")
    if differs(cfg, agg):
        print("conservative (the highest tested speed with no trip at or below it; report.md has the table):")
        print("\n".join(safe_speed_table(cfg, agg, tested=True)))
        for r in cfg.rails:
            m, n = mean_ratio(cfg, agg, r, tested=True)
            if m is not None:
                print(f"mean FRA / simulated, conservative, {RAIL_NAMES[r]}: {m:.2f} over {n} grade(s)")
    nm = sum(len(d["nonmonotone"]) for d in agg.values())
    print(f"non-monotone cases: {nm} (listed in {out / 'report.md'})")
    print(f"figures: {', '.join(os.path.basename(p) for p in paths)} in {out}")
    return 0 if not s.failed else 1


def cmd_report(a):
    from .report import report, safe_speed_table
    from .store import Store
    from .study import StudyConfig

    out = pathlib.Path(a.out)
    db = out / "study.sqlite"
    if not db.is_file():
        raise SystemExit(f"no store at {db}")
    store = Store(db)
    cfgd = store.study()
    if cfgd is None:
        raise SystemExit(f"{db} holds no study configuration")
    model = a.model or cfgd.get("model") or store.models()[0]
    cfg = StudyConfig.from_dict(cfgd)
    text, paths, agg = report(cfg, store, model, str(out))
    print("\n".join(safe_speed_table(cfg, agg)))
    print(f"report: {out / 'report.md'}; figures: {len(paths)} PNG in {out}")
    return 0


def cmd_run(a):
    from .single import main as single

    single(a.fmu, a.speed, a.grade, a.rail, a.distance, a.outdir)
    return 0


def cmd_bench(a):
    from .bench import bench

    bench(a.fmu, runs=a.runs, speed=a.speed, distance=a.distance, max_workers=a.max_workers)
    return 0


def main(argv=None):
    p = argparse.ArgumentParser(prog="railwagon", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="cmd", required=True)
    ps = sub.add_parser("study", help="the safe-speed study (defaults: the full study, 10 seeds, 1000 m)")
    _study_args(ps, FULL)
    pq = sub.add_parser("quick", help="the quick study: 1 seed, 500 m, bisection to 2 m/s")
    _study_args(pq, QUICK)
    pr = sub.add_parser("report", help="figures and report.md from the store")
    pr.add_argument("--out", default="out/study")
    pr.add_argument("--model", default=None, help="FMU build hash (default: the study's)")
    pn = sub.add_parser("run", help="one run with its report and plots (the former main job)")
    pn.add_argument("speed", nargs="?", type=float, default=40.0)
    pn.add_argument("grade", nargs="?", type=int, default=1)
    pn.add_argument("rail", nargs="?", type=int, default=2)
    pn.add_argument("distance", nargs="?", type=float, default=500.0)
    pn.add_argument("outdir", nargs="?", default=None)
    pn.add_argument("--fmu", default=default_fmu())
    pb = sub.add_parser("bench", help="parallel efficiency and harness overhead (prints)")
    pb.add_argument("--fmu", default=default_fmu())
    pb.add_argument("--runs", type=int, default=6)
    pb.add_argument("--speed", type=float, default=60.0)
    pb.add_argument("--distance", type=float, default=100.0)
    pb.add_argument("--max-workers", type=int, default=2)
    a = p.parse_args(argv)
    if a.cmd == "study":
        return cmd_study(a)
    if a.cmd == "quick":
        return cmd_study(a, quick=True)
    if a.cmd == "report":
        return cmd_report(a)
    if a.cmd == "run":
        return cmd_run(a)
    return cmd_bench(a)


if __name__ == "__main__":
    sys.exit(main())
