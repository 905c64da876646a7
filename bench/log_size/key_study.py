#!/usr/bin/env python3
"""Re-key full-signature logs offline: what coarser keys and per-pixel budgets would buy.

A log written with K >= max depth holds every path's exact signature, so any key that is a
function of the signature can be counted from it without rendering again. This gives the
design's key for every K from one render (checked against the renders of the sweep), and keys
the renderer does not have: vertex labels dropped from the middle (and the last vertex), the
middle length capped, a prefix that counts only diffuse vertices. It also measures what a
top-N-entries-per-pixel budget leaves out.
Writes key_study.csv, budget.csv and lengths.csv (entries and energy by path length).
Standard library only (reads logs with lpl.py).
"""

import argparse
import csv
import sys
from pathlib import Path

import lpl


def unlabelled(kind):
    """A kind without its object and material labels (event, scattering and lobe remain)."""
    return ":".join(p for p in kind.split(":") if not p.startswith(("o=", "m=")))


def make_scheme(k, coarse=None, coarse_last=False, cap=None, diffuse=None):
    """A key function of (signature, emitter): DESIGN.md's key, optionally coarsened.

    With `diffuse` (a set of kind ids), the exact prefix runs through the k-th diffuse vertex
    rather than the k-th vertex, so specular and glossy chains do not use up K.
    """

    def key(sig, emitter):
        n = len(sig)
        if diffuse is not None:
            k_here, seen = n, 0
            for i, kind in enumerate(sig):
                seen += kind in diffuse
                if seen == k:
                    k_here = i + 1
                    break
            return make_scheme(k_here, coarse, coarse_last, cap)(sig, emitter)
        if n <= k + 1:
            return sig, emitter
        middle = sig[k:n - 1]
        last = sig[-1]
        if coarse is not None:
            middle = [coarse[m] for m in middle]
            if coarse_last:
                last = -1 - coarse[last]
        length = len(middle) if cap is None else min(len(middle), cap)
        return sig[:k], tuple(sorted(set(middle))), length, last, emitter

    return key


def schemes(log):
    ids = {}
    coarse = [ids.setdefault(unlabelled(kind), len(ids)) for kind in log.kinds]
    out = {f"design K={k}": make_scheme(k) for k in range(0, 7)}
    out["full signature"] = make_scheme(10 ** 6)
    for k in (1, 2, 4):
        out[f"K={k} middle unlabelled"] = make_scheme(k, coarse)
    out["K=1 middle+last unlabelled"] = make_scheme(1, coarse, True)
    out["K=1 middle+last unlabelled length<=2"] = make_scheme(1, coarse, True, 2)
    diffuse = {i for i, kind in enumerate(log.kinds) if kind.split(":")[1:2] == ["D"]}
    for k in (1, 2, 4):
        out[f"K={k} diffuse vertices"] = make_scheme(k, diffuse=diffuse)
    return out


def luminance(r, g, b):
    return 0.2126 * r + 0.7152 * g + 0.0722 * b


def count_entries(log, key_of):
    counts = []
    for _, entries in log.pixels:
        keys = set()
        for key_id, _, _, _ in entries:
            key = log.keys[key_id]
            keys.add(key_of(key.prefix, key.emitter))
        counts.append(len(keys))
    counts.sort()
    return (sum(counts) / len(counts), counts[min(len(counts) - 1, len(counts) * 95 // 100)],
            counts[-1])


def budget_tails(pixels, budgets):
    """Per budget N: the mean and max share of a pixel's |luminance| outside its top N entries."""
    out = {}
    for n in budgets:
        shares = []
        for _, entries in pixels:
            lum = sorted((abs(luminance(r, g, b)) for _, r, g, b in entries), reverse=True)
            total = sum(lum)
            shares.append(sum(lum[n:]) / total if total > 0 else 0.0)
        out[n] = (sum(shares) / len(shares), max(shares))
    return out


def lengths(log):
    """Per number of scattering vertices: entries per pixel and share of the |luminance|."""
    entries, energy = {}, {}
    for _, pixel in log.pixels:
        for key_id, r, g, b in pixel:
            n = len(log.keys[key_id].prefix)
            entries[n] = entries.get(n, 0) + 1
            energy[n] = energy.get(n, 0.0) + abs(luminance(r, g, b))
    total = sum(energy.values()) or 1.0
    return {n: (entries[n] / len(log.pixels), energy[n] / total) for n in sorted(entries)}


def rekey_pixels(log, key_of):
    """The log's pixels with entries merged under another key function."""
    merged = []
    for _, entries in log.pixels:
        sums = {}
        for key_id, r, g, b in entries:
            key = log.keys[key_id]
            s = sums.setdefault(key_of(key.prefix, key.emitter), [0.0, 0.0, 0.0])
            s[0] += r
            s[1] += g
            s[2] += b
        merged.append((0.0, [(0, *v) for v in sums.values()]))
    return merged


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, required=True, help="results/log_size")
    parser.add_argument("--budgets", default="16,32,64,128")
    args = parser.parse_args()
    logs = sorted((args.out / "logs").glob("*_kfull.lpl"))
    if not logs:
        sys.exit("key_study.py: no *_kfull.lpl logs in " + str(args.out / "logs"))
    rows, budget_rows, length_rows = [], [], []
    budgets = [int(n) for n in args.budgets.split(",")]
    for path in logs:
        log = lpl.read(path)
        study, scene = path.name.split("_")[:2]
        spp = int(log.info["samples"].split(":")[1]) - int(log.info["samples"].split(":")[0])
        depth = int(log.info["max_depth"])
        roulette = log.roulette_start
        for name, key_of in schemes(log).items():
            mean, p95, most = count_entries(log, key_of)
            rows.append({"study": study, "scene": scene, "spp": spp, "max_depth": depth,
                         "roulette_start": roulette, "scheme": name, "entries_mean": round(mean, 3), "entries_p95": p95,
                         "entries_max": most})
        for n, (per_pixel, share) in lengths(log).items():
            length_rows.append({"study": study, "scene": scene, "spp": spp, "max_depth": depth,
                                "roulette_start": roulette, "scattering_vertices": n,
                                "entries_per_pixel": round(per_pixel, 3),
                                "energy_share": f"{share:.5f}"})
        # The budget applies to the design's key at the default K = 4.
        design = rekey_pixels(log, make_scheme(4))
        for n, (mean, most) in budget_tails(design, budgets).items():
            budget_rows.append({"study": study, "scene": scene, "spp": spp, "max_depth": depth,
                                "roulette_start": roulette, "budget": n, "outside_mean": f"{mean:.5f}",
                                "outside_max": f"{most:.5f}"})
        print(f"key_study.py: {path.name}: {len(log.keys)} signatures", flush=True)
    for name, fields, table in (
            ("key_study.csv", ["study", "scene", "spp", "max_depth", "roulette_start", "scheme",
                               "entries_mean", "entries_p95", "entries_max"], rows),
            ("budget.csv", ["study", "scene", "spp", "max_depth", "roulette_start", "budget",
                            "outside_mean", "outside_max"], budget_rows),
            ("lengths.csv", ["study", "scene", "spp", "max_depth", "roulette_start",
                             "scattering_vertices", "entries_per_pixel", "energy_share"],
             length_rows)):
        with open(args.out / name, "w", newline="", encoding="utf-8") as out:
            writer = csv.DictWriter(out, fieldnames=fields)
            writer.writeheader()
            writer.writerows(table)
    print("key_study.py: wrote key_study.csv, budget.csv and lengths.csv in", args.out)


if __name__ == "__main__":
    main()
