#!/usr/bin/env python3
"""Plots of the global-vs-local re-solve suite (scripts/bench_resolve.sh).

    scripts/plot_local_vs_global.py out/local_vs_global.csv out

writes out/local_vs_global_time.png (re-solve seconds against game states,
log-log, one colour per family: global solid, local dashed) and
out/local_vs_global_ratio.png (global seconds / local seconds per step).
Rows without a local time (local re-solving not built) have no local point
and no ratio; the plots say so instead of drawing one.
"""
import csv
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def load(path):
    series = defaultdict(list)
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            key = f"{row['family']} ({row['size']} regions)" if row["family"] != "grid" else f"grid (N={row['size']})"
            local = float(row["local_seconds"]) if row["local_seconds"] else None
            series[key].append((int(row["states"]), float(row["global_seconds"]), local, row["change"]))
    for points in series.values():
        points.sort()
    return series


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: plot_local_vs_global.py CSV OUT_DIR")
    series = load(sys.argv[1])
    out = sys.argv[2]
    any_local = any(p[2] is not None for pts in series.values() for p in pts)
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]

    fig, ax = plt.subplots(figsize=(9, 6))
    for i, (name, pts) in enumerate(sorted(series.items())):
        c = colours[i % len(colours)]
        ax.plot([p[0] for p in pts], [p[1] for p in pts], "o-", color=c, label=f"{name} global")
        loc = [(p[0], p[2]) for p in pts if p[2] is not None]
        if loc:
            ax.plot([p[0] for p in loc], [p[1] for p in loc], "x--", color=c, label=f"{name} local")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("states of the grown game")
    ax.set_ylabel("re-solve seconds (resolve(), median)")
    title = "Re-solving a grown mission: global vs local"
    if not any_local:
        title += "\n(local: not built in this run — global only)"
    ax.set_title(title)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8, loc="upper left")
    fig.tight_layout()
    fig.savefig(f"{out}/local_vs_global_time.png", dpi=110)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(9, 6))
    if any_local:
        for i, (name, pts) in enumerate(sorted(series.items())):
            r = [(p[0], p[1] / p[2]) for p in pts if p[2] is not None and p[2] > 0]
            if r:
                ax.plot([p[0] for p in r], [p[1] for p in r], "o-", color=colours[i % len(colours)], label=name)
        ax.axhline(1, color="grey", lw=1)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.legend(fontsize=8)
        ax.grid(True, which="both", alpha=0.3)
    else:
        ax.text(0.5, 0.5, "local re-solving not built in this run:\nno ratio to show",
                ha="center", va="center", fontsize=14, transform=ax.transAxes)
        ax.set_xticks([])
        ax.set_yticks([])
    ax.set_xlabel("states of the grown game")
    ax.set_ylabel("global seconds / local seconds")
    ax.set_title("Speed-up of local re-solving (above 1: local is faster)")
    fig.tight_layout()
    fig.savefig(f"{out}/local_vs_global_ratio.png", dpi=110)
    plt.close(fig)
    print(f"wrote {out}/local_vs_global_time.png and {out}/local_vs_global_ratio.png")


if __name__ == "__main__":
    main()
