"""The safe-speed study: grades x rail cases x seeds, a bisection per criterion set, on Dask.

The driver (this process) holds every search (`search.safe_speed_search`, one per grade, rail
case, seed and criterion set) and the store. A search's next speed is answered from the store
when that run is there (one run serves every criterion set at its speed, and a rerun skips every
finished run), or becomes a Dask task, shared by every search that waits for it. Each finished
run is written to the store as it arrives. The results are a pure function of the stored runs
(`evaluate` replays the searches against the store), so they do not depend on the number of
workers or on interruptions.

A bisection probe stops once every criterion set of the study is decided at its speed (each set
has a tripped criterion: `criteria.stop_groups`); the verdicts latch, so the rest of the run
cannot change them. The stop rule depends on the study's sets alone, never on which searches
happen to wait, so a probe's stored row is the same with any number of workers. A probe that
stopped early answers only the sets it decided; a set it did not decide (another study's set, or
a grid speed, whose runs are always complete) gets the complete run, which replaces it.
"""

import logging
import math
import os
import sys
import time
import zlib
from dataclasses import asdict, dataclass, field

from . import criteria
from .fmu import fmu_hash
from .search import safe_speed_search
from .store import Store, run_key

RAIL_NAMES = {1: "similar", 2: "dissimilar"}


@dataclass
class StudyConfig:
    grades: list = field(default_factory=lambda: [1, 2, 3, 4, 5, 6])
    rails: list = field(default_factory=lambda: [1, 2])
    seeds: list = field(default_factory=lambda: list(range(1, 11)))
    distance: float = 1000.0  # m after the fade-in
    fade_in: float = 50.0  # m (the FMU's default)
    lo: float = 5.0
    hi: float = 150.0
    tol: float = 1.0
    checks: int = 2
    sets: list = field(default_factory=lambda: list(criteria.SETS))
    speeds: list = field(default_factory=list)  # a fixed grid instead of (or with) bisection
    grid_seeds: list = field(default_factory=list)  # seeds of the grid runs (default: all)
    bisection: bool = True
    extra: dict = field(default_factory=dict)  # other FMU start values
    stop_early: bool = True  # probes stop once every set is decided (module doc)

    def cells(self):
        return [(g, r, s) for g in self.grades for r in self.rails for s in self.seeds]

    def grid_cells(self):
        seeds = self.grid_seeds or self.seeds
        return [(g, r, s) for g in self.grades for r in self.rails for s in seeds]

    def key(self, model, grade, rail, seed, speed):
        return run_key(model, grade, rail, seed, speed, self.distance, self.fade_in, self.extra)

    def spec(self, grade, rail, seed, speed):
        return {"speed": float(speed), "grade": int(grade), "rail": int(rail), "seed": int(seed),
                "distance": float(self.distance), "fade_in": float(self.fade_in),
                "extra": dict(self.extra)}

    def max_probes(self):
        """Upper bound on the probes of one search."""
        return 2 + max(0, math.ceil(math.log2((self.hi - self.lo) / self.tol))) + self.checks

    @staticmethod
    def from_dict(d):
        return StudyConfig(**{k: v for k, v in d.items() if k in StudyConfig.__dataclass_fields__})


class Search:
    def __init__(self, cell, cset, cfg):
        self.cell, self.set = cell, cset
        self.gen = safe_speed_search(cfg.lo, cfg.hi, cfg.tol, cfg.checks)
        self.speed = next(self.gen)
        self.done = False
        self.result = None
        self.failed = ""
        self.probes = 0

    def send(self, verdict):
        self.probes += 1
        try:
            self.speed = self.gen.send(verdict)
        except StopIteration as stop:
            self.done, self.result = True, stop.value


def evaluate(cfg, runs_index, model):
    """Replays every search against the stored runs.

    Returns {(grade, rail, seed, set): SearchResult or None when incomplete}. Non-monotone
    speeds are those the search's own check found plus every other stored run of that cell
    below the safe speed that is unsafe for the set. `first_trip` and `tested_safe` (the
    conservative limit: the highest tested speed with no trip at or below it) are taken over
    every stored run of the cell that decides the set (the grid's, other sets' probes).
    """
    out = {}
    for cell in cfg.cells():
        g, r, s = cell
        cell_runs = [run for k, run in runs_index.items()
                     if k[1:4] == (g, r, s) and k[0] == model]
        for cset in cfg.sets:
            search = Search(cell, cset, cfg)
            while not search.done:
                run = runs_index.get(cfg.key(model, g, r, s, search.speed))
                verdict = None if run is None else criteria.unsafe(run, cset)
                if verdict is None:
                    break
                search.send(verdict)
            res = search.result if search.done else None
            if res is not None and res.censored != "below":
                extra = [run["speed"] for run in cell_runs
                         if run["speed"] < res.safe - 1e-9 and criteria.unsafe(run, cset) is True]
                res.nonmonotone = sorted({round(v, 6) for v in res.nonmonotone} | {round(v, 6) for v in extra})
            if res is not None:
                res.first_trip, tested = tested_limit(cell_runs, cset)
                # Other sets' probes inside the bisection's bracket may be safe above its limit:
                # the conservative limit is never above the bisection's (stored speeds are
                # rounded to 1e-6 m/s, the search's are not: the same speed within that).
                res.tested_safe = None if tested is None else \
                    res.safe if tested > res.safe - 2e-6 else tested
            out[(g, r, s, cset)] = res
    return out


def tested_limit(cell_runs, cset):
    """(lowest speed of `cell_runs` that is unsafe for `cset` or None, highest speed that is safe
    with every decided run at or below it safe, or None when the lowest decided speed trips)."""
    decided = [(run["speed"], v) for run in cell_runs
               if (v := criteria.unsafe(run, cset)) is not None]
    trips = [speed for speed, v in decided if v]
    safe = [speed for speed, v in decided if not v]
    if not trips:
        return None, max(safe, default=None)
    first = min(trips)
    return first, max((speed for speed in safe if speed < first), default=None)


def make_client(scheduler=None, workers=None):
    """A Dask client: to `scheduler` (tcp://host:8786) or to a new LocalCluster of `workers`
    single-threaded worker processes (default: the machine's cores)."""
    import warnings

    from dask.distributed import Client, LocalCluster

    # The scheduler's HTTP server falls back to a random port when 8787 is taken (another
    # cluster on the machine): harmless, the dashboard is off.
    warnings.filterwarnings("ignore", message="Port .* is already in use")
    if scheduler:
        return Client(scheduler), None
    cluster = LocalCluster(n_workers=workers or os.cpu_count(), threads_per_worker=1,
                           processes=True, dashboard_address=None, silence_logs=logging.CRITICAL)
    return Client(cluster), cluster


def estimate_cpu(cfg, runs, realtime=None):
    """CPU seconds for runs given as (speed) list, from the realtime factor (simulated s per CPU s)."""
    realtime = realtime or 5.0
    return sum((cfg.distance + cfg.fade_in) / v / realtime for v in runs)


def _complete(run):
    return run is not None and criteria.complete(run)


def plan(cfg, store, model):
    """The dry run: what is in the store and what the study would run (as text lines)."""
    index = store.index(model=model, distance=cfg.distance, fade_in=cfg.fade_in, extra=cfg.extra)
    lines = []
    grid = [(c, v) for c in cfg.grid_cells() for v in cfg.speeds]
    todo = [(c, v) for c, v in grid if not _complete(index.get(cfg.key(model, *c, v)))]
    lines.append(f"store {store.path}: {len(index)} runs of this FMU build ({model}) and run length")
    if cfg.speeds:
        lines.append(f"grid: {len(grid)} runs, {len(grid) - len(todo)} stored, {len(todo)} to run")
        for (g, r, s), v in grid:
            state = "stored" if _complete(index.get(cfg.key(model, g, r, s, v))) else "to run"
            lines.append(f"  grade {g} {RAIL_NAMES[r]:10s} seed {s:3d} {v:7.2f} m/s  {state}")
    if cfg.bisection:
        res = evaluate(cfg, index, model)
        open_ = [k for k, v in res.items() if v is None]
        n = cfg.max_probes()
        lines.append(
            f"bisection: {len(res)} searches ({len(cfg.cells())} cells x {len(cfg.sets)} criterion sets), "
            f"{len(res) - len(open_)} complete from the store, {len(open_)} to run; each probes "
            f"{cfg.hi:g} m/s first, then bisects [{cfg.lo:g}, {cfg.hi:g}] to {cfg.tol:g} m/s and checks "
            f"{cfg.checks} speeds below the limit: at most {n} runs per search, shared between the "
            f"sets of a cell")
        for (g, r, s, cset) in open_:
            lines.append(f"  grade {g} {RAIL_NAMES[r]:10s} seed {s:3d} {cset:14s} first probe "
                         f"{cfg.hi:g} m/s")
        cells_open = {k[:3] for k in open_}
        bound = len(cells_open) * n * 2
        lines.append(f"  bound: about {len(cells_open) * n} to {bound} runs for the open cells "
                     f"(the sets share most probes)")
    lines.append(f"run length {cfg.distance:g} m after a {cfg.fade_in:g} m fade-in; "
                 f"start values {cfg.extra or 'the FMU defaults'}")
    return lines


@dataclass
class Summary:
    stored_before: int = 0
    ran: int = 0
    failed: int = 0
    wall: float = 0.0
    task_cpu: float = 0.0
    fmu_time: float = 0.0
    task_time: float = 0.0
    simulated: float = 0.0
    interrupted: bool = False
    derailed: int = 0
    stalled: int = 0


def run_study(cfg, store, fmu_path, scheduler=None, workers=None, progress=True, name="study",
              client=None, log=print):
    """Runs what the store lacks; returns a Summary. Ctrl-C stops it cleanly (finished runs kept)."""
    model = fmu_hash(fmu_path)
    store.save_study(name, {**asdict(cfg), "model": model})
    index = store.index(model=model, distance=cfg.distance, fade_in=cfg.fade_in, extra=cfg.extra)
    summary = Summary(stored_before=len(index))
    t_start = time.perf_counter()

    searches = []
    if cfg.bisection:
        searches = [Search(c, cs, cfg) for c in cfg.cells() for cs in cfg.sets]
    needed_grid = [cfg.key(model, *c, v) for c in cfg.grid_cells() for v in cfg.speeds]
    grid_keys = set(needed_grid)

    waiting = {}  # key -> [Search]
    inflight = {}  # key -> future
    failed = {}

    def advance(s):
        while not s.done:
            k = cfg.key(model, *s.cell, s.speed)
            run = index.get(k)
            verdict = None if run is None else criteria.unsafe(run, s.set)
            if verdict is not None:
                s.send(verdict)
                continue
            if k in failed:
                s.done, s.failed = True, failed[k]
                return None
            waiting.setdefault(k, []).append(s)
            return k
        return None

    want = set()
    for s in searches:
        k = advance(s)
        if k:
            want.add(k)
    want |= {k for k in needed_grid if not _complete(index.get(k))}
    if not want:
        summary.wall = time.perf_counter() - t_start
        return summary

    own_cluster, own_client = None, client is None
    if client is None:
        client, own_cluster = make_client(scheduler, workers)
    from dask.distributed import as_completed

    with open(fmu_path, "rb") as f:
        blob = f.read()
    from .fmu import run_task

    blob_future = client.scatter(blob, broadcast=True)
    n_workers = max(1, len(client.scheduler_info().get("workers", {})))
    ac = as_completed()

    def submit(k):
        if k in inflight or _complete(index.get(k)) or k in failed:
            return
        _, g, r, s, v, *_ = k
        spec = cfg.spec(g, r, s, v)
        # Grid runs feed the figures and a probe that stopped early is rerun whole: complete;
        # other probes stop once the study's every set is decided (module doc).
        stop = None if k in grid_keys or k in index or not cfg.stop_early else criteria.stop_groups(cfg.sets, r)
        spec["stop_when"] = stop
        fut = client.submit(run_task, blob_future, model, spec, pure=False,
                            priority=int(1000 * (cfg.distance + cfg.fade_in) / v),
                            key=f"railwagon-run-{model}-{g}-{r}-{s}-{v:.6f}-{cfg.distance:g}-"
                                f"{cfg.fade_in:g}-{zlib.crc32(k[-1].encode()):x}-{'w' if stop is None else 's'}")
        fut.railwagon_key = k
        inflight[k] = fut
        ac.add(fut)

    for k in sorted(want, key=lambda k: k[4]):
        submit(k)

    def remaining_estimate():
        per_cell = {}
        for s in searches:
            if not s.done:
                per_cell[s.cell] = max(per_cell.get(s.cell, 0), cfg.max_probes() - s.probes)
        return sum(per_cell.values()) + len(inflight) - len(set(inflight) & set(waiting))

    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=len(inflight), unit="run", dynamic_ncols=True, file=sys.stderr,
                   desc="study", smoothing=0.05)

    def update_bar():
        if bar is None:
            return
        running = min(len(inflight), n_workers)
        bar.total = max(bar.n + len(inflight), bar.n + remaining_estimate())
        bar.set_postfix_str(f"done {summary.ran}, running {running}, queued "
                            f"{len(inflight) - running}, failed {summary.failed}, "
                            f"stored before {summary.stored_before}", refresh=False)
        bar.refresh()

    update_bar()
    try:
        for fut in ac:
            k = fut.railwagon_key
            inflight.pop(k, None)
            try:
                row = fut.result()
            except Exception as e:  # a lost worker (KilledWorker) or an error in the harness
                row = {"status": "error", "message": f"{type(e).__name__}: {e}"}
            if row.get("status") == "error":
                summary.failed += 1
                failed[k] = row.get("message", "")
                store.put_failure(k, failed[k])
                log(f"run failed: grade {k[1]} {RAIL_NAMES[k[2]]} seed {k[3]} {k[4]} m/s: "
                    f"{failed[k][:300]}", file=sys.stderr)
                for s in waiting.pop(k, []):
                    s.done, s.failed = True, failed[k]
            else:
                row["model"] = model
                row["extra"] = k[-1]
                store.put(row)
                summary.ran += 1
                summary.task_cpu += row.get("task_cpu") or 0.0
                summary.fmu_time += row.get("fmu_time") or 0.0
                summary.task_time += row.get("task_time") or 0.0
                summary.simulated += row.get("t_end") or 0.0
                summary.derailed += row["status"] == "derailed"
                summary.stalled += row["status"] == "stalled"
                stored = dict(row)
                stored["speed"] = k[4]
                index[k] = stored
                for s in waiting.pop(k, []):
                    nk = advance(s)
                    if nk:
                        submit(nk)
            if bar is not None:
                bar.update(1)
            update_bar()
    except KeyboardInterrupt:
        summary.interrupted = True
        for fut in list(inflight.values()):
            fut.cancel()
    finally:
        if bar is not None:
            bar.close()
        summary.wall = time.perf_counter() - t_start
        try:
            if own_client:
                client.close()
            if own_cluster is not None:
                own_cluster.close()
        except Exception:
            pass
    return summary
