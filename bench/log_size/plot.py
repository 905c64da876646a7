#!/usr/bin/env python3
"""Chart the path-log size study: entries and bytes per pixel against samples, per K and depth.

Reads log_size.csv and key_study.csv from the results directory and writes entries.png,
bytes.png, roulette.png (the Russian-roulette starts and reduced precisions) and key_study.png
beside them. Needs matplotlib (bench/log_size/run.sh makes a venv).
"""

import argparse
import csv
from collections import defaultdict
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (the backend must be chosen first)
from matplotlib.ticker import LogLocator, NullFormatter, ScalarFormatter  # noqa: E402

K_ORDER = ["1", "2", "3", "4", "5", "6", "full"]
SPP_TICKS = [16, 64, 256, 1024]


def log_log(ax, values):
    """Log-log axes with plain tick labels; a narrow range gets at least a factor of 6 shown."""
    ax.set_xscale("log", base=2)
    ax.set_yscale("log")
    ax.set_xticks(SPP_TICKS)
    ax.set_xticklabels([str(t) for t in SPP_TICKS])
    ax.yaxis.set_major_locator(LogLocator(base=10, subs=(1, 2, 5)))
    ax.yaxis.set_major_formatter(ScalarFormatter())
    ax.yaxis.set_minor_formatter(NullFormatter())
    low, high = min(values), max(values)
    if low > 0 and high / low < 6:
        ax.set_ylim(low / 2, high * 3)


def read_rows(path):
    with open(path, newline="", encoding="utf-8") as f:
        return list(csv.DictReader(f))


def series(rows, scene, depth, k, column):
    """(spp, value) points of one line, sorted by spp."""
    points = [(int(r["spp"]), float(r[column])) for r in rows
              if r["study"] == "size" and r["scene"] == scene
              and int(r["max_depth"]) == depth and r["k"] == k]
    return sorted(points)


def panel_grid(rows):
    scenes = sorted({r["scene"] for r in rows if r["study"] == "size"})
    depths = sorted({int(r["max_depth"]) for r in rows if r["study"] == "size"})
    fig, axes = plt.subplots(len(scenes), len(depths), figsize=(4.2 * len(depths),
                                                                3.4 * len(scenes)),
                             squeeze=False, sharex=True)
    return fig, axes, scenes, depths


def plot_per_k(rows, column, ylabel, title, out, target=None):
    """One panel per (scene, depth), one line per K, log-log."""
    fig, axes, scenes, depths = panel_grid(rows)
    colours = plt.cm.viridis([i / (len(K_ORDER) - 1) for i in range(len(K_ORDER))])
    for i, scene in enumerate(scenes):
        for j, depth in enumerate(depths):
            ax = axes[i][j]
            values = []
            for k, colour in zip(K_ORDER, colours):
                points = series(rows, scene, depth, k, column)
                values += [v for _, v in points]
                if points:
                    ax.plot(*zip(*points), marker="o", markersize=3, color=colour,
                            linestyle="--" if k == "full" else "-",
                            label="full (K = depth)" if k == "full" else f"K = {k}")
            if target:
                target(ax, rows, scene, depth)
            log_log(ax, values)
            ax.set_title(f"{scene}, max depth {depth}", fontsize=10)
            ax.grid(True, which="both", alpha=0.3)
            if i == len(scenes) - 1:
                ax.set_xlabel("samples per pixel")
            if j == 0:
                ax.set_ylabel(ylabel)
    axes[0][0].legend(fontsize=7, ncol=2)
    fig.suptitle(title, fontsize=11)
    fig.tight_layout()
    fig.savefig(out, dpi=90)
    plt.close(fig)


def growth_target(ax, rows, scene, depth):
    """The target: at most x1.5 from 256 to 1024 spp, drawn from the full log's 256 point."""
    points = dict(series(rows, scene, depth, "full", "entries_mean"))
    if 256 in points and points[256] > 0:
        ax.plot([256, 1024], [points[256], 1.5 * points[256]], color="red", linewidth=2,
                alpha=0.6, label="target: x1.5 from 256 to 1024")


def bytes_target(ax, rows, scene, depth):
    ax.axhline(2048, color="red", linewidth=1.5, alpha=0.6, label="target: 2 KB at 1024")


def plot_key_study(rows, out):
    """Entries per pixel of re-keyed full-signature logs (cornell crop, deepest depth)."""
    size_rows = [r for r in rows if r["study"] == "size" and r["scene"] == "cornell"]
    if not size_rows:
        return
    depth = max(int(r["max_depth"]) for r in size_rows)
    lines = defaultdict(list)
    for r in size_rows:
        if int(r["max_depth"]) == depth:
            lines[r["scheme"]].append((int(r["spp"]), float(r["entries_mean"])))
    wanted = ["full signature", "design K=4", "design K=1", "design K=0",
              "K=1 diffuse vertices", "K=1 middle unlabelled", "K=1 middle+last unlabelled",
              "K=1 middle+last unlabelled length<=2"]
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    for name in wanted:
        if name in lines:
            ax.plot(*zip(*sorted(lines[name])), marker="o", markersize=3, label=name)
    points = dict(sorted(lines.get("full signature", [])))
    if 256 in points:
        ax.plot([256, 1024], [points[256], 1.5 * points[256]], color="red", linewidth=2,
                alpha=0.6, label="target: x1.5 from 256 to 1024")
    log_log(ax, [v for line in lines.values() for _, v in line])
    ax.set_xlabel("samples per pixel")
    ax.set_ylabel("entries per pixel (mean)")
    ax.set_title(f"cornell crop, max depth {depth}: keys re-counted from the exact log",
                 fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out, dpi=90)
    plt.close(fig)


def plot_roulette(rows, out):
    """Entries and bytes per pixel (K = 6) of the Cornell crop against spp, per roulette start,
    the bytes also at the reduced precisions."""
    crop = [r for r in rows if r["scene"] == "cornell" and r["study"] in ("size", "roulette")
            and r["k"] == "6" and r.get("roulette_start")]
    if not crop:
        return
    depth = max(int(r["max_depth"]) for r in crop)
    crop = [r for r in crop if int(r["max_depth"]) == depth]
    starts = sorted({int(r["roulette_start"]) for r in crop})
    bits = sorted({c[len("bytes_per_pixel_m"):] for r in crop for c in r
                   if c.startswith("bytes_per_pixel_m") and r[c]}, key=int, reverse=True)
    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 4.2))
    for start in starts:
        line = sorted((int(r["spp"]), r) for r in crop if int(r["roulette_start"]) == start)
        spp = [s for s, _ in line]
        drawn = left.plot(spp, [float(r["entries_mean"]) for _, r in line], marker="o",
                          markersize=3, label=f"roulette from vertex {start}")
        colour = drawn[0].get_color()
        for column, style, label in [("bytes_per_pixel", "-", "23 bits")] + [
                (f"bytes_per_pixel_m{b}", ls, f"{b} bits") for b, ls in zip(bits, ("--", ":"))]:
            right.plot(spp, [float(r[column]) for _, r in line], style, color=colour,
                       marker="o", markersize=3, label=f"vertex {start}, {label}")
    right.axhline(2048, color="red", linewidth=1.5, alpha=0.6, label="target: 2 KB at 1024")
    byte_columns = ["bytes_per_pixel"] + [f"bytes_per_pixel_m{b}" for b in bits]
    for ax, label, values in (
            (left, "entries per pixel (mean)", [float(r["entries_mean"]) for r in crop]),
            (right, "bytes per pixel (.lpl v2)",
             [float(r[c]) for r in crop for c in byte_columns] + [2048])):
        log_log(ax, values)
        ax.set_xlabel("samples per pixel")
        ax.set_ylabel(label)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=6)
    fig.suptitle(f"cornell crop, max depth {depth}, K = 6: where Russian roulette starts",
                 fontsize=10)
    fig.tight_layout()
    fig.savefig(out, dpi=90)
    plt.close(fig)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("results", type=Path, help="results/log_size")
    args = parser.parse_args()
    rows = [r for r in read_rows(args.results / "log_size.csv") if r["k"] != "none"]
    plot_per_k(rows, "entries_mean", "entries per pixel (mean)",
               "Path-log entries per pixel (48x48 crop of 256x256)",
               args.results / "entries.png", growth_target)
    plot_per_k(rows, "bytes_per_pixel", "bytes per pixel (.lpl v2)",
               "Path-log bytes per pixel (48x48 crop of 256x256)",
               args.results / "bytes.png", bytes_target)
    plot_roulette(rows, args.results / "roulette.png")
    key_study = args.results / "key_study.csv"
    if key_study.exists():
        plot_key_study(read_rows(key_study), args.results / "key_study.png")
    print("plot.py: wrote entries.png, bytes.png, roulette.png and key_study.png in",
          args.results)


if __name__ == "__main__":
    main()
