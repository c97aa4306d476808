"""Tables, figures and the Markdown report, from the store alone (nothing is rerun).

FRA class speeds: 49 CFR 213.9(a), maximum allowable operating speed for passenger trains,
classes 1-5: 15, 30, 60, 80, 90 mph; 49 CFR 213.307(a), class 6: 110 mph. Grade k is compared
with class k, as the paper does (its Fig. 15).

Monte-Carlo statistics per grade and rail case: the median of the seeds' safe speeds and the
90 % interval between their 5th and 95th percentiles (linear interpolation between order
statistics, numpy's default). A seed safe at the upper bound of the search counts as that bound
(a lower bound of its safe speed): a median at the bound is printed ">= bound".
"""

import os

import numpy as np

from . import criteria
from .study import RAIL_NAMES, evaluate

MPH = 0.44704  # m/s per mph (exact)
FRA_MPH = {1: 15, 2: 30, 3: 60, 4: 80, 5: 90, 6: 110}


def fra_speed(grade):
    """FRA class speed for grade (class) 1-6, m/s."""
    return FRA_MPH[grade] * MPH


def _stats(vals, above, below, missing):
    d = {"n": len(vals), "missing": missing, "values": [float(v) for v in vals],
         "above": above, "below": below}
    if len(vals):
        d["median"] = float(np.median(vals))
        d["lo90"], d["hi90"] = (float(v) for v in np.percentile(vals, [5, 95]))
    return d


def aggregate(cfg, index, model):
    """{(grade, rail, set): dict(median, lo90, hi90, n, above, below, values, nonmonotone, missing,
    tested)}: the bisection's limits over the seeds, and in `tested` the same statistics of the
    conservative limits (`SearchResult.tested_safe`, `lo` where the lowest tested speed trips)."""
    res = evaluate(cfg, index, model)
    out = {}
    for g in cfg.grades:
        for r in cfg.rails:
            for cs in cfg.sets:
                rs = [(s, res[(g, r, s, cs)]) for s in cfg.seeds]
                done = [(s, x) for s, x in rs if x is not None]
                missing = len(rs) - len(done)
                d = _stats([x.safe for _, x in done], sum(x.censored == "above" for _, x in done),
                           sum(x.censored == "below" for _, x in done), missing)
                d["nonmonotone"] = [(s, x.safe, x.nonmonotone) for s, x in done if x.nonmonotone]
                tested = [cfg.lo if x.tested_safe is None else x.tested_safe for _, x in done]
                d["tested"] = _stats(tested, sum(x.first_trip is None for _, x in done),
                                     sum(x.tested_safe is None for _, x in done), missing)
                out[(g, r, cs)] = d
    return out


def _fmt(d, cfg):
    if d.get("n", 0) == 0:
        return "-"
    m = d["median"]
    if m >= cfg.hi - 1e-9:
        text = f">= {cfg.hi:g}"
    elif d["below"] and m <= cfg.lo + 1e-9:
        text = f"< {cfg.lo:g}"
    else:
        text = f"{m:.1f}"
    if d["n"] > 1:
        text += f" [{d['lo90']:.1f}, {d['hi90']:.1f}]"
    if d["missing"]:
        text += f" ({d['n']} of {d['n'] + d['missing']} seeds done)"
    return text


def _pick(d, tested):
    return d["tested"] if tested else d


def safe_speed_table(cfg, agg, cset="paper", tested=False):
    """Markdown table: safe speed per grade and rail case against the FRA class speeds (with
    `tested`, the conservative limits: no trip at any tested speed at or below)."""
    head = "| grade | FRA class speed mph (m/s) |"
    sep = "|---|---|"
    what = "no trip at or below, m/s" if tested else "safe speed m/s"
    for r in cfg.rails:
        head += f" {RAIL_NAMES[r]}: {what}, median [90 %] | FRA / simulated |"
        sep += "---|---|"
    lines = [head, sep]
    for g in cfg.grades:
        line = f"| {g} | {FRA_MPH[g]} ({fra_speed(g):.1f}) |"
        for r in cfg.rails:
            d = _pick(agg[(g, r, cset)], tested)
            ratio = "-"
            if d.get("n"):
                ratio = f"{fra_speed(g) / d['median']:.2f}"
                if d["median"] >= cfg.hi - 1e-9:
                    ratio = "<= " + ratio
            line += f" {_fmt(d, cfg)} | {ratio} |"
        lines.append(line)
    return lines


def _median_text(d, cfg):
    text = _fmt(d, cfg).split(" [")[0]
    t = _fmt(d["tested"], cfg).split(" [")[0]
    return text if t == text else f"{text} ({t})"


def criteria_table(cfg, agg):
    """Markdown table: median safe speed of every criterion set, per grade and rail case, with
    the conservative median in brackets where it is lower."""
    head = "| grade | rail |" + "".join(f" {cs} |" for cs in cfg.sets)
    lines = [head, "|---|---|" + "---|" * len(cfg.sets)]
    for g in cfg.grades:
        for r in cfg.rails:
            lines.append(f"| {g} | {RAIL_NAMES[r]} |" + "".join(
                f" {_median_text(agg[(g, r, cs)], cfg)} |" for cs in cfg.sets))
    return lines


def mean_ratio(cfg, agg, rail, cset="paper", tested=False):
    """Mean of FRA / simulated over the grades whose median is below the search bound."""
    ds = [(g, _pick(agg[(g, rail, cset)], tested)) for g in cfg.grades]
    rs = [fra_speed(g) / d["median"] for g, d in ds
          if d.get("n") and d["median"] < cfg.hi - 1e-9]
    return (float(np.mean(rs)), len(rs)) if rs else (None, 0)


def differs(cfg, agg, cset="paper"):
    """True when some seed's conservative limit of `cset` is below its bisection limit."""
    return any(d["tested"]["values"] != d["values"]
               for (g, r, cs), d in agg.items() if cs == cset)


# --- figures

FIGURES = [
    ("fig09_unloading_similar.png", 1, "max_unloading", "max dP/P0", "Fig. 9: wheel unloading, similar rails"),
    ("fig10_body_az_similar.png", 1, "max_body_az", "max |body az| (m/s2)",
     "Fig. 10: car body vertical acceleration, similar rails"),
    ("fig13_unloading_dissimilar.png", 2, "max_unloading", "max dP/P0",
     "Fig. 13: wheel unloading, dissimilar rails"),
    ("fig14_qp_dissimilar.png", 2, "max_qp", "max Q/P", "Fig. 14: derailment quotient Q/P, dissimilar rails"),
    ("fig16_body_az_dissimilar.png", 2, "max_body_az", "max |body az| (m/s2)",
     "Fig. 16: car body vertical acceleration, dissimilar rails"),
    ("fig17_body_ay_dissimilar.png", 2, "max_body_ay", "max |body ay| (m/s2)",
     "Fig. 17: car body lateral acceleration, dissimilar rails"),
]


def figures(cfg, index, model, agg, outdir):
    """Writes the paper's Figs. 9, 10, 13-17 as PNG into outdir; returns the paths."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    os.makedirs(outdir, exist_ok=True)
    runs = [r for k, r in index.items() if k[0] == model and r["seed"] in cfg.seeds]
    paths = []
    colors = plt.cm.viridis(np.linspace(0, 0.9, 6))
    for name, rail, key, ylabel, title in FIGURES:
        if rail not in cfg.rails:
            continue
        fig, ax = plt.subplots(figsize=(7, 4.5))
        stopped_any = False
        for g in cfg.grades:
            cases = [r for r in runs if r["grade"] == g and r["rail"] == rail and r[key] is not None]
            rs = [r for r in cases if criteria.complete(r)]
            c = colors[(g - 1) % 6]
            if rs:
                speeds = sorted({r["speed"] for r in rs})
                med = [float(np.median([r[key] for r in rs if r["speed"] == v])) for v in speeds]
                ax.plot(speeds, med, "-o", color=c, ms=3, lw=1, label=f"grade {g}")
                der = [r for r in rs if r["status"] != "ok"]
                if der:
                    ax.plot([r["speed"] for r in der], [r[key] for r in der], "x", color=c, ms=6)
            # Probes that stopped once decided: their maxima are those up to the stop.
            stopped = [r for r in cases if not criteria.complete(r)]
            if stopped:
                stopped_any = True
                ax.plot([r["speed"] for r in stopped], [r[key] for r in stopped], "^", mfc="none",
                        color=c, ms=5, lw=0, label=None if rs else f"grade {g}")
        if key == "max_unloading":
            ax.axhline(criteria.UNLOADING_LIMIT, color="k", ls=":", lw=0.8, label="eq. 4 limit 0.6")
        ax.set(xlabel="speed (m/s)", ylabel=ylabel, title=title)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
        fig.text(0.01, 0.01, f"median over {len(cfg.seeds)} seed(s) per tested speed; x: run ended "
                 f"by fmi2Discard; {cfg.distance:g} m runs"
                 + ("\nopen ^: a probe stopped once every set was decided (its maximum up to then, a lower bound)"
                    if stopped_any else ""), fontsize=7)
        fig.tight_layout(rect=(0, 0.05 if stopped_any else 0.03, 1, 1))
        path = os.path.join(outdir, name)
        fig.savefig(path, dpi=110)
        plt.close(fig)
        paths.append(path)

    # Fig. 15: safe speed per grade with the 90 % interval, against the FRA class speeds.
    fig, ax = plt.subplots(figsize=(7, 4.5))
    grades = np.array(cfg.grades)
    ax.plot(grades, [fra_speed(g) for g in grades], "s-", color="k", label="FRA class speed (49 CFR 213.9, 213.307)")
    for j, r in enumerate(cfg.rails):
        d = [agg[(g, r, "paper")] for g in grades]
        ok = [i for i, x in enumerate(d) if x.get("n")]
        if not ok:
            continue
        med = np.array([d[i]["median"] for i in ok])
        lo = med - np.array([d[i]["lo90"] for i in ok])
        hi = np.array([d[i]["hi90"] for i in ok]) - med
        crit = "eq. 4" if r == 1 else "eqs. 4 and 5"
        x = grades[ok] + (j - 0.5) * 0.12
        eb = ax.errorbar(x, med, yerr=[lo, hi], fmt="o", capsize=4,
                         label=f"model, {RAIL_NAMES[r]} rails ({crit}), median, 90 % interval")
        top = med >= cfg.hi - 1e-9
        if top.any():  # safe at the search bound: a lower bound
            ax.plot(x[top], med[top] + 3, "^", color=eb[0].get_color(), ms=6)
    ax.axhline(cfg.hi, color="grey", ls=":", lw=0.8, label=f"search bound {cfg.hi:g} m/s (^: safe there)")
    ax.set(xlabel="line grade (FRA class)", ylabel="safe speed (m/s)", title="Fig. 15: safe speed per grade",
           xticks=list(grades))
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    path = os.path.join(outdir, "fig15_safe_speed.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    paths.append(path)
    return paths


def report(cfg, store, model, outdir, timing_lines=()):
    """Writes report.md and the figures into outdir; returns (markdown text, figure paths)."""
    index = store.index(model=model, distance=cfg.distance, fade_in=cfg.fade_in, extra=cfg.extra)
    agg = aggregate(cfg, index, model)
    paths = figures(cfg, index, model, agg, outdir)
    runs = [r for k, r in index.items() if r["seed"] in cfg.seeds and r["grade"] in cfg.grades
            and r["rail"] in cfg.rails]
    md = ["# RailWagon safe-speed study", ""]
    md.append(f"FMU build {model}; grades {cfg.grades}, rails {[RAIL_NAMES[r] for r in cfg.rails]}, "
              f"seeds {cfg.seeds[0]}..{cfg.seeds[-1]} ({len(cfg.seeds)}), {cfg.distance:g} m after a "
              f"{cfg.fade_in:g} m fade-in, bisection in [{cfg.lo:g}, {cfg.hi:g}] m/s to {cfg.tol:g} m/s, "
              f"{cfg.checks} monotonicity checks; start values {cfg.extra or 'the FMU defaults'}.")
    md.append("")
    md.append("## Safe speed, the paper's criteria (similar rails: eq. 4; dissimilar: eqs. 4 and 5)")
    md.append("")
    md += safe_speed_table(cfg, agg)
    md.append("")
    for r in cfg.rails:
        m, n = mean_ratio(cfg, agg, r)
        if m is not None:
            md.append(f"Mean FRA / simulated, {RAIL_NAMES[r]} rails, over the {n} grade(s) with a "
                      f"limit below {cfg.hi:g} m/s: {m:.2f} (the paper: about 0.75).")
    md.append("")
    if differs(cfg, agg):
        md.append("### The same, conservative: the highest tested speed with no trip at or below it")
        md.append("")
        md.append("Where the verdict is not monotone in speed (below), a speed under the bisection's "
                  "limit trips; this table takes, per seed, the highest speed with every tested speed "
                  "at or below it safe (over every stored run of the cell: probes, checks, grid).")
        md.append("")
        md += safe_speed_table(cfg, agg, tested=True)
        md.append("")
        for r in cfg.rails:
            m, n = mean_ratio(cfg, agg, r, tested=True)
            if m is not None:
                md.append(f"Mean FRA / simulated, conservative, {RAIL_NAMES[r]} rails, over {n} "
                          f"grade(s): {m:.2f}.")
        md.append("")
    if cfg.bisection:
        md.append("## Median safe speed of each criterion set (m/s)")
        md.append("")
        md.append("In brackets, where lower: the median of the conservative limits (no trip at or "
                  "below, among the tested speeds).")
        md.append("")
        md += criteria_table(cfg, agg)
        md.append("")
    nm = [(g, r, cs, d["nonmonotone"]) for (g, r, cs), d in agg.items() if d["nonmonotone"]]
    md.append("## Monotonicity")
    md.append("")
    if nm:
        md.append("Cases where a speed below the safe speed found was unsafe (the verdict is not "
                  "monotone in speed there; the safe speed reported is the bisection's):")
        md.append("")
        for g, r, cs, items in nm:
            for s, safe, speeds in items:
                why = []
                for v in speeds:
                    run = index.get(cfg.key(model, g, r, s, v))
                    note = {"derailed": " (physical derailment)", "stalled": " (integration failure)"}.get(
                        run["status"], "") if run else ""
                    why.append(f"{v:g} m/s{note}")
                md.append(f"- grade {g}, {RAIL_NAMES[r]}, seed {s}, {cs}: safe at {safe:g} m/s but "
                          f"unsafe at {', '.join(why)}")
    else:
        md.append("No case found: every tested speed below each safe speed was safe.")
    md.append("")
    ended = [r for r in runs if r["status"] != "ok"]
    md.append(f"## Runs: {len(runs)} stored, {sum(r['status'] == 'derailed' for r in runs)} physical "
              f"derailments, {sum(r['status'] == 'stalled' for r in runs)} integration failures, "
              f"{sum(not criteria.complete(r) for r in runs)} probes stopped once every criterion set "
              f"was decided")
    md.append("")
    for r in ended[:40]:
        what = f"derailed at t = {r['t_end']:.3f} s, x = {r['x_end']:.1f} m, {r['wheel']}" \
            if r["status"] == "derailed" else f"integration failure at t = {r['t_end']:.3f} s"
        md.append(f"- grade {r['grade']}, {RAIL_NAMES[r['rail']]}, seed {r['seed']}, {r['speed']:g} m/s: {what}")
    if len(ended) > 40:
        md.append(f"- ... and {len(ended) - 40} more")
    fmu = sum(r["fmu_time"] or 0 for r in runs)
    sim = sum(r["t_end"] or 0 for r in runs)
    cpu = sum(r["task_cpu"] or 0 for r in runs)
    md.append("")
    md.append(f"Cost of the stored runs: {sim:.0f} s simulated, {fmu:.0f} s wall inside the FMU, "
              f"{cpu:.0f} s worker CPU ({sim / max(cpu, 1e-9):.1f} simulated s per CPU s).")
    md += list(timing_lines)
    md.append("")
    md.append("## Figures")
    md.append("")
    for p in paths:
        md.append(f"- ![{os.path.basename(p)}]({os.path.basename(p)})")
    text = "\n".join(md) + "\n"
    with open(os.path.join(outdir, "report.md"), "w") as f:
        f.write(text)
    return text, paths, agg
