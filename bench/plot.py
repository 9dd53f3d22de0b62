#!/usr/bin/env python3
"""Plots gr1x_bench's JSON output (see bench/bench_gr1x.cpp for the names).

usage: plot.py BENCH_JSON [OUT_DIR]

Writes OUT_DIR/enumerate.png, solve.png, speedup.png, throughput.png,
end_to_end.png and prints a Markdown summary of the medians. Works on runs
with or without --benchmark_repetitions (uses the median aggregate when
there is one, the single run otherwise).
"""
import json
import os
import re
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

SCALE = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}
TARGET_E2E_S = 0.5
TARGET_VISITS = 150e6
TARGET_SPEEDUP = 1.6


def parse_name(run_name):
    """'solve/parallel/threads:2/onehot/N:200/M:8/real_time' -> dict."""
    parts = [p for p in run_name.split("/") if p != "real_time"]
    info = {"family": parts[0], "engine": None, "threads": None, "flags": []}
    for p in parts[1:]:
        m = re.fullmatch(r"(threads|N|M):(\d+)", p)
        if m:
            info[{"threads": "threads", "N": "N", "M": "M"}[m.group(1)]] = int(m.group(2))
        elif p in ("onehot", "binary"):
            info["encoding"] = p
        elif p in ("blocked", "free", "ltlmop", "merged"):
            info["flags"].append(p)
        elif info["engine"] is None and info["family"] != "enumerate":
            info["engine"] = p
    return info


def load(path):
    with open(path) as f:
        data = json.load(f)
    runs = defaultdict(dict)  # run_name -> aggregate -> entry
    for b in data.get("benchmarks", []):
        if b.get("error_occurred"):
            continue
        agg = b.get("aggregate_name", "") if b.get("run_type") == "aggregate" else "single"
        runs[b.get("run_name", b["name"])][agg] = b
    rows = []
    for name, aggs in runs.items():
        med = aggs.get("median") or aggs.get("single") or aggs.get("mean")
        if med is None:
            continue
        row = parse_name(name)
        row["name"] = name
        row["seconds"] = med["real_time"] * SCALE[med.get("time_unit", "ns")]
        sd = aggs.get("stddev")
        row["stddev"] = sd["real_time"] * SCALE[sd.get("time_unit", "ns")] if sd else 0.0
        row["counters"] = {k: v for k, v in med.items() if isinstance(v, (int, float))}
        row["repetitions"] = med.get("repetitions", 1)
        rows.append(row)
    return data.get("context", {}), rows


_COLORS = {}


def color(key):
    """One colour per engine × threads (or per series key) across all figures."""
    if key not in _COLORS:
        _COLORS[key] = plt.get_cmap("tab10")(len(_COLORS) % 10)
    return _COLORS[key]


MARKERS = {4: "s", 8: "o", 9: "^", 10: "D"}


def label(r):
    name = f"{r['engine']} ×{r['threads']}" if r.get("threads") else r["engine"]
    return " ".join([name] + r.get("flags", []))


def series(rows, family, key, extra=lambda r: True):
    out = defaultdict(list)
    for r in rows:
        if r["family"] == family and extra(r):
            out[key(r)].append(r)
    for k in out:
        out[k].sort(key=lambda r: r.get("N", 0))
    return out


def plot_enumerate(rows, out):
    s = series(rows, "enumerate", lambda r: " ".join([r["encoding"]] + r["flags"]) + f" M={r['M']}"
               + (f" ×{r['threads']}" if r.get("threads") else ""))
    if not s:
        return None
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for k, rs in sorted(s.items()):
        ax.errorbar([r["N"] for r in rs], [r["seconds"] for r in rs], yerr=[r["stddev"] for r in rs],
                    marker=MARKERS.get(rs[0]["M"], "o"), capsize=3, label=k)
    ax.set(xscale="log", yscale="log", xlabel="regions N", ylabel="build_game time (s, median)",
           title="Enumeration time vs N")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    return save(fig, out, "enumerate.png")


def plot_solve(rows, out):
    s = series(rows, "solve", lambda r: (r["M"], label(r)))
    if not s:
        return None
    ms = sorted({m for m, _ in s})
    fig, axes = plt.subplots(1, len(ms), figsize=(6.5 * len(ms), 4.5), squeeze=False)
    for ax, m in zip(axes[0], ms):
        for (mm, lab), rs in sorted(s.items()):
            if mm != m:
                continue
            ax.errorbar([r["N"] for r in rs], [r["seconds"] for r in rs], yerr=[r["stddev"] for r in rs],
                        marker="o", capsize=3, label=lab, color=color(lab),
                        linestyle="--" if rs[0]["threads"] == 1 else "-")
        enc = next(r["encoding"] for (mm, _), rr in s.items() if mm == m for r in rr)
        ax.set(xscale="log", yscale="log", xlabel="regions N", ylabel="solve time (s, median)",
               title=f"Solve time vs N ({enc}, M={m} letters)")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    return save(fig, out, "solve.png")


def plot_speedup(rows, out):
    """Speedup 1→2 threads: from the solve sweep (ratio of medians) and the side-by-side speedup runs."""
    s = series(rows, "solve", lambda r: (r["engine"], r["M"]), lambda r: r["engine"] != "reference")
    side = [r for r in rows if r["family"] == "speedup"]
    if not s and not side:
        return None
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for (eng, m), rs in sorted(s.items()):
        by_n = defaultdict(dict)
        for r in rs:
            by_n[r["N"]][r["threads"]] = r["seconds"]
        ns = sorted(n for n, t in by_n.items() if 1 in t and 2 in t)
        if ns:
            ax.plot(ns, [by_n[n][1] / by_n[n][2] for n in ns], marker=MARKERS.get(m, "o"), color=color(eng),
                    linestyle="-" if m == 8 else "--", label=f"{eng}, M={m} (ratio of medians)")
    for r in side:
        ax.scatter([r["N"]], [r["counters"].get("speedup", 0)], marker="*", s=200, zorder=5,
                   color=color(r["engine"]), edgecolors="black",
                   label=f"{r['engine']}, {r['encoding']} M={r['M']} (side by side)")
    ax.axhline(TARGET_SPEEDUP, color="red", linestyle=":", label=f"target {TARGET_SPEEDUP}×")
    ax.axhline(1.0, color="gray", linewidth=0.8)
    ax.set(xscale="log", xlabel="regions N", ylabel="t(1 thread) / t(2 threads)",
           title="2-thread speedup of solve")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    return save(fig, out, "speedup.png")


def plot_throughput(rows, out):
    rs = [r for r in rows if r["family"] in ("throughput", "solve") and "edge_visits_per_s" in r["counters"]]
    if not rs:
        return None
    fig, ax = plt.subplots(figsize=(10, 4.5))
    s = series(rs, "solve", lambda r: (label(r), r["M"]), lambda r: r["engine"] != "reference")
    for (lab, m), rr in sorted(s.items()):
        ax.plot([r["N"] for r in rr], [r["counters"]["edge_visits_per_s"] / 1e6 for r in rr],
                marker=MARKERS.get(m, "o"), color=color(lab), label=f"{lab}, M={m}",
                linestyle="--" if rr[0]["threads"] == 1 else "-")
    for r in rs:
        if r["family"] == "throughput":
            ax.scatter([r["N"]], [r["counters"]["edge_visits_per_s"] / 1e6], marker="*", s=200, zorder=5,
                       color=color(label(r)), edgecolors="black",
                       label=f"{label(r)} large ({r['encoding']} M={r['M']}, {r['counters'].get('edges', 0)/1e6:.0f}M edges)")
    ax.axhline(TARGET_VISITS / 1e6, color="red", linestyle=":", label="target 150 M/s (2 threads)")
    ax.set(xscale="log", xlabel="regions N", ylabel="edge visits / s (millions)",
           title="Fixpoint throughput (SolveStats::edge_visits / wall time)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    return save(fig, out, "throughput.png")


def plot_end_to_end(rows, out):
    rs = sorted((r for r in rows if r["family"] == "end_to_end"), key=label)
    if not rs:
        return None
    fig, ax = plt.subplots(figsize=(7, 4.5))
    phases = [("generate_s", "generate"), ("enumerate_s", "build_game"), ("solve_s", "solve + decide")]
    bottom = [0.0] * len(rs)
    xs = range(len(rs))
    for key, name in phases:
        vals = [r["counters"].get(key, 0.0) for r in rs]
        ax.bar(xs, vals, bottom=bottom, label=name)
        bottom = [b + v for b, v in zip(bottom, vals)]
    for x, r in zip(xs, rs):
        ax.text(x, r["seconds"], f"{r['seconds']:.3g} s", ha="center", va="bottom")
    ax.axhline(TARGET_E2E_S, color="red", linestyle=":", label="target 0.5 s")
    ax.set_xticks(list(xs), [label(r) for r in rs])
    r0 = rs[0]
    ax.set(ylabel="seconds (median)", title=f"End to end, {r0['encoding']} N={r0['N']} M={r0['M']}")
    ax.legend(loc="upper center", fontsize=8, ncol=5)  # above the bars: the limit leaves room
    ax.set_ylim(0, max(r["seconds"] for r in rs) * 1.35)
    return save(fig, out, "end_to_end.png")


def save(fig, out, name):
    fig.tight_layout()
    path = os.path.join(out, name)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def summary(context, rows):
    print(f"# gr1x_bench summary ({context.get('date', '')}, {context.get('num_cpus', '?')} CPUs, "
          f"load avg {context.get('load_avg', '?')})")
    print("medians of the repetitions; `±` is the standard deviation\n")
    print("| benchmark | time (s) | states | edges | edge visits/s | other |")
    print("|---|---|---|---|---|---|")
    for r in rows:
        c = r["counters"]
        other = []
        for k in ("speedup", "t1_s", "t2_s", "generate_s", "enumerate_s", "solve_s"):
            if k in c:
                other.append(f"{k}={c[k]:.3g}")
        evs = f"{c['edge_visits_per_s'] / 1e6:.0f} M" if "edge_visits_per_s" in c else (
            f"{c['edge_visits_per_s_2t'] / 1e6:.0f} M (2t)" if "edge_visits_per_s_2t" in c else "")
        print(f"| {r['name'].replace('/real_time', '')} | {r['seconds']:.4g} ± {r['stddev']:.2g} | "
              f"{c.get('states', 0):.0f} | {c.get('edges', 0):.0f} | {evs} | {' '.join(other)} |")


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    path = sys.argv[1]
    out = sys.argv[2] if len(sys.argv) > 2 else os.path.dirname(os.path.abspath(path))
    os.makedirs(out, exist_ok=True)
    context, rows = load(path)
    if not rows:
        sys.exit(f"{path}: no successful benchmark runs")
    for f in (plot_enumerate, plot_solve, plot_speedup, plot_throughput, plot_end_to_end):
        p = f(rows, out)
        if p:
            print(f"wrote {p}", file=sys.stderr)
    summary(context, rows)


if __name__ == "__main__":
    main()
