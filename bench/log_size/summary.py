#!/usr/bin/env python3
"""Turn the CSVs of results/log_size into the Markdown tables of docs/pathlog.md.

Writes summary.md beside the CSVs: sizes, growth, target verdicts, certification, render and
evaluation time, deep OpenEXR against .lpl, damage, other encodings, band layouts and codecs,
coarser keys, budgets and path lengths.
Standard library only.
"""

import argparse
import csv
from collections import defaultdict
from pathlib import Path

KS = ["1", "2", "3", "4", "5", "6", "full"]


def read(path):
    if not path.exists():
        return []
    with open(path, newline="", encoding="utf-8") as f:
        return list(csv.DictReader(f))


def table(header, rows):
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(lines) + "\n"


def index(rows, *fields):
    out = {}
    for r in rows:
        out[tuple(r[f] for f in fields)] = r
    return out


def cell(by, key, column, fmt="{:.1f}"):
    """One value of the row `key`, formatted, or "-" when that render is not in the sweep."""
    r = by.get(key)
    return fmt.format(float(r[column])) if r and r.get(column) not in (None, "") else "-"


def size_tables(rows):
    by = index([r for r in rows if r["study"] == "size"], "scene", "max_depth", "spp", "k")
    out = []
    for scene in sorted({k[0] for k in by}):
        body = []
        for depth in sorted({k[1] for k in by if k[0] == scene}, key=int):
            for spp in sorted({k[2] for k in by if k[0] == scene}, key=int):
                at = (scene, depth, spp)
                body.append([
                    depth, spp,
                    " / ".join(cell(by, at + (k,), "entries_mean")
                               for k in ("1", "4", "6", "full")),
                    " / ".join(cell(by, at + ("4",), c, "{:.0f}")
                               for c in ("entries_p95", "entries_max")),
                    " / ".join(cell(by, at + (k,), "bytes_per_pixel", "{:.0f}")
                               for k in ("1", "4", "full")),
                    " / ".join(cell(by, at + (k,), "keys", "{:.0f}") for k in ("4", "full")),
                    cell(by, at + ("4",), "vray_exact", "{:.0f}") + "/"
                    + cell(by, at + ("4",), "vray_total", "{:.0f}"),
                ])
        window = next(r["window"] for k, r in by.items() if k[0] == scene)
        out.append(f"**{scene}**, window {window} of 256x256\n\n" + table(
            ["depth", "spp", "entries/px mean, K = 1 / 4 / 6 / full", "K = 4 p95 / max",
             "bytes/px, K = 1 / 4 / full", "keys, K = 4 / full", "V-Ray exact (crop, K = 4)"],
            body))
    return "\n".join(out)


def growth_table(rows):
    by = index([r for r in rows if r["study"] == "size"], "scene", "max_depth", "spp", "k")
    body = []
    for scene, depth in sorted({(k[0], k[1]) for k in by}, key=lambda x: (x[0], int(x[1]))):
        cells = []
        for k in KS:
            a, b = by.get((scene, depth, "256", k)), by.get((scene, depth, "1024", k))
            cells.append(f"{float(b['entries_mean']) / float(a['entries_mean']):.2f}"
                         if a and b and float(a["entries_mean"]) > 0 else "-")
        body.append([scene, depth] + cells
                    + [cell(by, (scene, depth, "1024", "4"), "bytes_per_pixel", "{:.0f}")])
    return table(["scene", "depth"] + [f"K = {k}" for k in KS] + ["B/px at 1024, K = 4"], body)


def roulette_rows(rows):
    """The Cornell crop by (roulette start, depth, spp, k): the size study's renders are start 5."""
    return index([r for r in rows if r["scene"] == "cornell" and r["study"] in ("size", "roulette")
                  and r.get("roulette_start")], "roulette_start", "max_depth", "spp", "k")


def roulette_table(rows):
    by = roulette_rows(rows)
    bits = sorted({c[len("bytes_per_pixel_m"):] for r in rows for c in r
                   if c.startswith("bytes_per_pixel_m")}, key=int, reverse=True)
    reference = {}  # per depth and spp: start 5's noise x CPU time
    for (start, depth, spp, k), r in by.items():
        if start == "5" and k == "none" and r.get("relative_variance"):
            reference[depth, spp] = float(r["relative_variance"]) * float(r["render_cpu_seconds"])
    body = []
    for start, depth, spp in sorted({key[:3] for key in by},
                                    key=lambda x: (int(x[1]), int(x[0]), int(x[2]))):
        at = (start, depth, spp)
        k6, plain = by.get(at + ("6",)), by.get(at + ("none",))
        lower = by.get((start, depth, "256", "6"))
        growth = (f"{float(k6['entries_mean']) / float(lower['entries_mean']):.2f}"
                  if spp == "1024" and k6 and lower else "")
        cost = "-"
        if plain and plain.get("relative_variance") and (depth, spp) in reference:
            ratio = (float(plain["relative_variance"]) * float(plain["render_cpu_seconds"])
                     / reference[depth, spp])
            cost = f"{ratio:.2f}"
        body.append([start, depth, spp,
                     " / ".join(cell(by, at + ("6",), c, "{:.0f}")
                                for c in ("entries_mean", "entries_p95", "entries_max")),
                     cell(by, at + ("full",), "entries_mean"), growth,
                     " / ".join([cell(by, at + ("6",), "bytes_per_pixel", "{:.0f}")]
                                + [cell(by, at + ("6",), f"bytes_per_pixel_m{b}", "{:.0f}")
                                   for b in bits]),
                     cell(by, at + ("none",), "render_cpu_seconds", "{:.2f}"),
                     cell(by, at + ("6",), "render_cpu_seconds", "{:.2f}"), cost])
    return table(["roulette from", "depth", "spp", "entries/px K = 6, mean / p95 / max",
                  "exact log", "x from 256", "B/px K = 6 at " + " / ".join(["23"] + bits) + " bits",
                  "CPU s, no log", "CPU s, K = 6 log",
                  "variance x CPU s, against start 5"], body)


def certification_table(rows, cert):
    amb = defaultdict(list)
    for c in cert:
        if c["study"] == "certification" and c["exact"] == "False" and c["name"].startswith("v"):
            amb[c["spp"], c["max_depth"], c["k"]].append(
                f"`{c['expression']}` {float(c['ambiguous_fraction_of_aov']):.1e}")
    by = index([r for r in rows if r["study"] == "certification"], "spp", "max_depth", "k")
    body = []
    for spp, depth in sorted({(k[0], k[1]) for k in by}, key=lambda x: (int(x[0]), int(x[1]))):
        for k in KS:
            r = by.get((spp, depth, k))
            if not r:
                continue
            deep = "".join("5" if r["deep5_exact"] == "True" else "-") + \
                "".join("6" if r["deep6_exact"] == "True" else "-")
            body.append([spp, depth, k, f"{r['vray_exact']}/{r['vray_total']}",
                         "; ".join(amb[spp, depth, k]) or "-", deep,
                         f"{float(r['entries_mean']):.2f}", f"{float(r['bytes_per_pixel']):.0f}",
                         r["keys"], r["eval_seconds"]])
    return table(["spp", "depth", "K", "V-Ray exact", "ambiguous (share of the AOV)",
                  "deep{5,6} exact", "entries/px", "B/px", "keys", "eval s (37 AOVs)"], body)


def time_table(rows):
    by = index([r for r in rows if r["study"] == "size"], "scene", "max_depth", "spp", "k")
    body = []
    for scene, depth, spp in sorted({k[:3] for k in by},
                                    key=lambda x: (x[0], int(x[1]), int(x[2]))):
        at = (scene, depth, spp)
        cells = [cell(by, at + (k,), "render_seconds", "{:.2f}") for k in ("1", "4", "full")]
        evals = [cell(by, at + (k,), "eval_seconds", "{:.2f}") for k in ("1", "4", "full")]
        body.append([scene, depth, spp, cell(by, at + ("none",), "render_seconds", "{:.2f}"),
                     " / ".join(cells), " / ".join(evals)])
    return table(["scene", "depth", "spp", "render s, no log", "render s, K = 1 / 4 / full",
                  "eval s (37 AOVs), K = 1 / 4 / full"], body)


def deep_table(deep):
    wanted = ["size_cornell_s1024_d16_k6.lpl", "size_cornell_s1024_d8_k6.lpl",
              "size_cornell_s1024_d16_kfull.lpl", "size_mirror_s1024_d16_k6.lpl"]
    body = []
    for log in wanted:
        for r in deep:
            if r["log"] == log:
                body.append([log.replace(".lpl", ""), r["format"], r["entries"],
                             f"{int(r['bytes']) / 1e6:.2f}", f"{int(r['table_bytes']) / 1e6:.2f}",
                             r["bytes_per_pixel"], r["bytes_per_entry"],
                             f"{float(r['write_seconds']):.3f}", f"{float(r['read_seconds']):.3f}",
                             r["keys_exact"], r["values_max_rel"], r["underflows"],
                             r["flatten_max_rel"]])
    return table(["log", "format", "entries", "MB", "of which tables MB", "B/px", "B/entry",
                  "write CPU s", "read CPU s", "keys exact", "entry error / pixel",
                  "entries underflowed", "flatten vs beauty (rel)"], body)


def corruption_table(corruption):
    counts = defaultdict(lambda: defaultdict(int))
    for r in corruption:
        counts[r["file"], r["damage"]][r["outcome"]] += int(r["count"])
    outcomes = sorted({r["outcome"] for r in corruption})
    body = [[f, d] + [counts[f, d].get(o, 0) for o in outcomes] for f, d in sorted(counts)]
    return table(["file", "damage"] + outcomes, body)


def encoding_table(encoding):
    body = [[r["log"].replace(".lpl", ""), r["encoding"], r["payload_bytes_per_entry"],
             r["bytes_per_pixel"]] for r in encoding if "cornell" in r["log"]]
    return table(["log", "pixel-band encoding", "payload B/entry", "file B/px"], body)


def codec_table(codec):
    body = [[Path(r["log"]).stem, r["layout"], r["codec"], r["band_bytes_per_pixel"],
             r["compress_cpu_s"], r["decompress_cpu_s"]] for r in codec if "cornell" in r["log"]]
    return table(["log", "band layout", "codec", "band B/px", "compress CPU s",
                  "decompress CPU s"], body)


def key_study_table(key_study):
    by = index(key_study, "study", "scene", "max_depth", "spp", "scheme")
    schemes = list(dict.fromkeys(r["scheme"] for r in key_study))
    body = []
    for scheme in schemes:
        cells = []
        for depth in ("8", "16"):
            a = by.get(("size", "cornell", depth, "256", scheme))
            b = by.get(("size", "cornell", depth, "1024", scheme))
            cells += [f"{float(b['entries_mean']):.1f}" if b else "-",
                      f"{float(b['entries_mean']) / float(a['entries_mean']):.2f}"
                      if a and b else "-"]
        full = by.get(("certification", "cornell", "16", "64", scheme))
        cells.append(f"{float(full['entries_mean']):.2f}" if full else "-")
        body.append([scheme] + cells)
    return table(["key", "depth 8: entries/px at 1024", "x from 256",
                  "depth 16: entries/px at 1024", "x from 256", "full frame 64 spp depth 16"],
                 body)


def budget_table(budget):
    body = [[r["spp"], r["max_depth"], r["budget"], f"{100 * float(r['outside_mean']):.2f} %",
             f"{100 * float(r['outside_max']):.2f} %"]
            for r in budget if r["study"] == "size" and r["scene"] == "cornell"
            and r["max_depth"] == "16" and r["spp"] in ("256", "1024")]
    return table(["spp", "depth", "N entries kept", "energy outside, mean over pixels",
                  "worst pixel"], body)


def lengths_table(lengths):
    body = [[r["scattering_vertices"], r["entries_per_pixel"],
             f"{100 * float(r['energy_share']):.2f} %"]
            for r in lengths if r["study"] == "size" and r["scene"] == "cornell"
            and r["max_depth"] == "16" and r["spp"] == "1024"]
    return table(["scattering vertices", "entries/px", "share of the energy"], body)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("results", type=Path)
    args = parser.parse_args()
    r = args.results
    rows = read(r / "log_size.csv")
    sections = [
        ("Sizes (48x48 crop)", size_tables(rows)),
        ("Growth of entries/px from 256 to 1024 spp", growth_table(rows)),
        ("Russian roulette's start and reduced precision (cornell crop)", roulette_table(rows)),
        ("Certification, cornell full frame 256x256", certification_table(
            rows, read(r / "certification.csv"))),
        ("Render and evaluation time (s, 1 thread, shared machine)", time_table(rows)),
        ("Deep OpenEXR against .lpl", deep_table(read(r / "deep_exr.csv"))),
        ("Damage", corruption_table(read(r / "corruption.csv"))),
        ("Other encodings of the bands", encoding_table(read(r / "encoding.csv"))),
        ("Band layouts and codecs (1 thread, best of 3)", codec_table(read(r / "codec.csv"))),
        ("Coarser keys, re-counted from the exact logs", key_study_table(
            read(r / "key_study.csv"))),
        ("Top-N budget per pixel (design key K = 4)", budget_table(read(r / "budget.csv"))),
        ("Exact log by path length (cornell crop, 1024 spp, depth 16)",
         lengths_table(read(r / "lengths.csv"))),
    ]
    text = "".join(f"## {title}\n\n{body}\n" for title, body in sections)
    (r / "summary.md").write_text(text, encoding="utf-8")
    print("summary.py: wrote", r / "summary.md")


if __name__ == "__main__":
    main()
