#!/usr/bin/env python3
"""The tables of docs/performance.md, from the CSVs in the results directory.

Writes summary.md beside the CSVs: one block per table, each between
`<!-- generated: NAME -->` and `<!-- end: NAME -->`. With --doc FILE, replaces the blocks of the
same names in FILE and leaves every other line as it is (the prose is written by hand).
Standard library only.
"""

import argparse
import math
import re
from collections import defaultdict
from pathlib import Path

import common

INTEGRATORS = ["mis", "bsdf", "light"]
AOV_ORDER = ["beauty", "lighting", "gi", "specular", "reflection", "refraction", "emission",
             "sss"]
# Points at the top of each curve used for its slope: past the fixed costs, where it is
# straight if it is going to be.
SLOPE_POINTS = 4


def table(header, rows):
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(lines) + "\n"


def slope(points):
    """Least-squares slope of log(error) against log(time) over the last points."""
    points = points[-SLOPE_POINTS:]
    if len(points) < 2:
        return None
    xs = [math.log(t) for t, _ in points]
    ys = [math.log(e) for _, e in points]
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    var = sum((x - mx) ** 2 for x in xs)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / var if var > 0 else None


# An integrator is biased for a layer (it cannot produce part of it) when, at its largest sample
# count, the layer's energy differs from the reference's by more than BIAS_SIGMAS standard
# errors of that ratio, and by more than BIAS_FLOOR. The standard error is estimated from the
# relative RMSE over the pixel count (rel. RMSE / sqrt(pixels): pixel errors taken as
# independent), which a heavy-tailed layer (light's glossy fireflies) makes wide.
BIAS_SIGMAS = 3
BIAS_FLOOR = 0.01


def time_to(points, target):
    """CPU seconds at which a curve reaches `target` error, and whether that is extrapolated.

    Interpolated in log-log between measured points; past the last point, extrapolated along
    1/sqrt(t), the rate every unbiased estimator reaches (callers rule out biased ones)."""
    for (t0, e0), (t1, e1) in zip(points, points[1:]):
        if e0 >= target >= e1 and e0 > e1:
            f = math.log(e0 / target) / math.log(e0 / e1)
            return t0 * (t1 / t0) ** f, False
    if points and min(e for _, e in points) <= target:
        return next(t for t, e in points if e <= target), False
    t_last, e_last = points[-1]
    return t_last * (e_last / target) ** 2, True


def seconds(value):
    return f"{value:.0f} s" if value >= 100 else f"{value:.3g} s"


def times(ratio):
    return f"×{ratio:.0f}" if ratio >= 10 else f"×{ratio:.2g}"


def curves(rows):
    """(scene, aov, integrator) -> [(net CPU seconds, relative RMSE)] sorted by spp."""
    out = defaultdict(list)
    for r in sorted(rows, key=lambda r: int(r["spp"])):
        if r["rel_rmse"]:
            out[(r["scene"], r["aov"], r["integrator"])].append(
                (float(r["sample_cpu_seconds"]), float(r["rel_rmse"])))
    return out


def energy(rows):
    """(scene, aov, integrator) -> (the layer's energy over the reference's at the top spp,
    whether that is a bias)."""
    top = max(int(r["spp"]) for r in rows)
    out = {}
    for r in rows:
        if int(r["spp"]) != top or not r.get("mean_ratio"):
            continue
        width, height = (int(v) for v in r["res"].split("x"))
        ratio = float(r["mean_ratio"])
        standard_error = float(r["rel_rmse"]) / math.sqrt(width * height)
        biased = abs(ratio - 1) > max(BIAS_FLOOR, BIAS_SIGMAS * standard_error)
        out[(r["scene"], r["aov"], r["integrator"])] = (ratio, biased)
    return out


def limit_classes(limits):
    """(scene, aov, integrator) -> the classes of paths lpe-render's report says the integrator
    never samples and mis does: what makes it structurally biased against the reference."""
    classes = {}
    for r in limits:
        names = set()
        for text in r["structurally_black"].split("; "):
            name = text.split(", such as")[0].strip()
            if name and name != "all of it":
                names.add(name)
        classes[(r["scene"], r["aov"], r["integrator"])] = names
    return {key: sorted(names - classes.get((key[0], key[1], "mis"), set()))
            for key, names in classes.items() if key[2] != "mis"}


def error_tables(rows, gaps):
    by = curves(rows)
    ratio = energy(rows)
    blocks = []
    scenes = list(dict.fromkeys(r["scene"] for r in rows))
    top = max(int(r["spp"]) for r in rows)
    for scene in scenes:
        info = next(r for r in rows if r["scene"] == scene)
        body = []
        for aov in AOV_ORDER:
            aov_rows = [r for r in rows if r["scene"] == scene and r["aov"] == aov]
            if not aov_rows:
                continue
            share = float(aov_rows[0]["ref_share"])
            if share == 0:
                body.append([f"`{aov}`", "0 (no light)", "—", "—", "—"])
                continue
            cells = [f"`{aov}`", f"{100 * share:.3g} %"]
            for integrator in INTEGRATORS:
                points = by.get((scene, aov, integrator), [])
                s = slope(points)
                found = ratio.get((scene, aov, integrator))
                cell = f"{points[-1][1]:.3g}, {s:+.2f}" if points and s is not None else "—"
                if found is not None:
                    e, biased = found
                    mark = "**" if biased else ""
                    cell += f", {mark}{100 * e:.0f} %{mark}"
                if gaps.get((scene, aov, integrator)):
                    cell += " †"
                cells.append(cell.replace("-", "−"))
            body.append(cells)
        blocks.append(f"**{scene}** ({info['res']}, reference mis {info['ref_spp']} spp, "
                      f"seed {common.REFERENCE_SEED}):\n\n"
                      + table(["AOV", "share of beauty"]
                              + [f"`{i}` at {top} spp" for i in INTEGRATORS], body))
    return "\n".join(blocks)


def time_to_error_table(rows, gaps):
    """Per scene and AOV: the CPU time each integrator needs to reach mis's error at the
    largest spp, and its ratio to mis's; "never" for an integrator biased on that layer."""
    by = curves(rows)
    ratio = energy(rows)
    body = []
    scenes = list(dict.fromkeys(r["scene"] for r in rows))
    for scene in scenes:
        for aov in AOV_ORDER:
            mis = by.get((scene, aov, "mis"), [])
            if not mis:
                continue
            target = mis[-1][1]
            cells = [scene, f"`{aov}`", f"{target:.3g}", seconds(mis[-1][0])]
            for integrator in ("bsdf", "light"):
                points = by.get((scene, aov, integrator), [])
                e, biased = ratio.get((scene, aov, integrator), (1.0, False))
                dagger = " †" if gaps.get((scene, aov, integrator)) else ""
                if not points:
                    cells.append("—")
                elif biased:
                    cells.append(f"never (finds {100 * e:.0f} %){dagger}")
                else:
                    t, extrapolated = time_to(points, target)
                    cells.append(f"{'≈' if extrapolated else ''}{seconds(t)} "
                                 f"({times(t / mis[-1][0])}){dagger}")
            body.append(cells)
    return table(["scene", "AOV", "target: mis's error at the top", "mis", "bsdf", "light"],
                 body)


def limits_table(gaps):
    """What lpe-render's report says each integrator never samples beyond what mis misses:
    per scene and integrator, each class of paths and the AOVs it takes light from."""
    grouped = defaultdict(lambda: defaultdict(list))
    for (scene, aov, integrator), names in gaps.items():
        for name in names:
            grouped[(scene, integrator)][name].append(aov)
    body = []
    for (scene, integrator), by_class in sorted(grouped.items()):
        for name, aovs in sorted(by_class.items()):
            ordered = sorted(aovs, key=lambda a: AOV_ORDER.index(a) if a in AOV_ORDER else 99)
            body.append([scene, f"`{integrator}`", name, ", ".join(f"`{a}`" for a in ordered)])
    return table(["scene", "integrator", "never sampled (mis samples it)", "AOVs it is part of"],
                 body)


def sample_cost_table(rows):
    """Per scene and integrator: the fitted fixed CPU time and time per sample."""
    body = []
    seen = set()
    for r in rows:
        key = (r["scene"], r["integrator"])
        if key in seen:
            continue
        seen.add(key)
        mis = next(m for m in rows if m["scene"] == r["scene"] and m["integrator"] == "mis")
        per_sample = float(r["ns_per_sample"])
        body.append([r["scene"], r["res"], f"`{r['integrator']}`",
                     f"{float(r['fixed_cpu_seconds']):.2f} s",
                     f"{float(r['startup_cpu_seconds']):.2f} s", f"{per_sample:.0f} ns",
                     f"{per_sample / float(mis['ns_per_sample']):.2f}"])
    return table(["scene", "res", "integrator", "fixed CPU (fit)", "1×1 render CPU",
                  "CPU per sample (fit)", "per sample, ÷ mis"], body)


def render_cost_table(rows):
    body = []
    for study, label in (("spp", "spp"), ("res", "res"), ("depth", "max_depth")):
        part = [r for r in rows if r["study"] == study]
        keys = sorted({(int(r["pixels"]), int(r["spp"]), int(r["max_depth"])) for r in part})
        for pixels, spp, depth in keys:
            pair = {int(r["log"]): r for r in part if (int(r["pixels"]), int(r["spp"]),
                                                      int(r["max_depth"])) == (pixels, spp,
                                                                               depth)}
            without, with_log = float(pair[0]["cpu_seconds"]), float(pair[1]["cpu_seconds"])
            body.append([study, pair[1]["res"], spp, depth, f"{without:.2f}", f"{with_log:.2f}",
                         f"{100 * (with_log / without - 1):+.0f} %",
                         f"{float(pair[1]['bytes_per_pixel']):.0f}",
                         f"{float(pair[1]['entries_per_pixel']):.1f}",
                         f"{int(pair[1]['log_bytes']) / 1e6:.2f}"])
    return table(["varied", "res", "spp", "depth", "CPU s, no log", "CPU s, --log",
                  "log overhead", "log B/px", "entries/px", "log MB"], body)


def eval_cost_table(rows):
    body = []
    for r in sorted(rows, key=lambda r: (r["study"], int(r["pixels"]), int(r["expressions"]))):
        size = int(r["file_bytes"])
        phases = float(r["read_seconds"]) + float(r["compile_seconds"]) + float(
            r["evaluate_seconds"])
        body.append([r["study"], r["res"], r["spp"], r["expressions"], f"{size / 1e6:.2f}",
                     f"{float(r['comp_cpu_seconds']):.3f}", f"{float(r['comp_wall_seconds']):.3f}",
                     f"{1e3 * float(r['read_seconds']):.1f}",
                     f"{1e3 * float(r['compile_seconds']):.2f}",
                     f"{1e3 * float(r['evaluate_seconds']):.1f}",
                     f"{size / phases / 1e6:.0f}"])
    return table(["varied", "res", "spp", "expressions", "log MB", "lpe-comp eval CPU s",
                  "wall s", "read ms", "compile ms", "evaluate ms",
                  "MB/s (read + compile + evaluate)"], body)


def throughput_table(row):
    size = int(row["file_bytes"])
    read, compile_, evaluate = (float(row[k]) for k in ("read_seconds", "compile_seconds",
                                                        "evaluate_seconds"))
    whole = read + compile_ + evaluate
    memcpy = float(row["memcpy_file_bytes_seconds"])
    memcpy_memory = float(row["memcpy_memory_bytes_seconds"])
    wall = float(row["comp_wall_seconds"])
    rate = lambda seconds: f"{size / seconds / 1e6:,.0f} MB/s"  # noqa: E731
    body = [
        ["log file", f"{size / 1e6:,.0f} MB ({size / int(row['pixels']):.0f} B/px, "
                     f"{int(row['entries']) / int(row['pixels']):.1f} entries/px, "
                     f"{int(row['keys']):,} keys)", ""],
        ["render with `--log` (all cores)", f"{float(row['render_wall_seconds']):.0f} s wall, "
                                           f"{float(row['render_cpu_seconds']):.0f} s CPU", ""],
        ["read and validate (`read_path_log`)", f"{read:.2f} s", rate(read)],
        ["compile 20 expressions", f"{1e3 * compile_:.1f} ms", ""],
        ["evaluate 20 expressions (one `evaluate_log` pass for all)", f"{evaluate:.2f} s", rate(evaluate)],
        ["**read + compile + evaluate**", f"**{whole:.2f} s**", f"**{rate(whole)}**"],
        ["`lpe-comp eval` process, writing the 20-layer EXR", f"{wall:.2f} s wall, "
                                                             f"{float(row['comp_cpu_seconds']):.2f} s CPU, "
                                                             f"{int(row['comp_max_rss_kb']) / 1e6:.1f} GB peak",
         rate(wall)],
        ["`memcpy` of the file's bytes", f"{1e3 * memcpy:.0f} ms", rate(memcpy)],
        ["`memcpy` of the in-memory entries "
         f"({int(row['memory_bytes']) / 1e6:,.0f} MB)", f"{1e3 * memcpy_memory:.0f} ms",
         f"{int(row['memory_bytes']) / memcpy_memory / 1e6:,.0f} MB/s"],
        ["**ratio** memcpy rate : read + compile + evaluate rate", f"**{whole / memcpy:,.0f} : 1**",
         ""],
        ["ratio memcpy rate : evaluate alone (the log in memory)", f"{evaluate / memcpy:,.0f} : 1",
         ""],
    ]
    return (f"{row['scene']} {row['res']}, {row['spp']} spp, depth {row['max_depth']}, "
            f"{row['expressions']} expressions:\n\n" + table(["what", "time", "rate"], body))


def environment_block(out):
    path = out / "environment.txt"
    text = path.read_text().strip() if path.exists() else "(no environment.txt)"
    return "```\n" + text + "\n```\n"


def splice(doc, blocks):
    """Replaces each generated block of the document by the new one of the same name."""
    text = doc.read_text()
    for name, body in blocks.items():
        pattern = re.compile(rf"(<!-- generated: {name} -->\n).*?(<!-- end: {name} -->)", re.S)
        if not pattern.search(text):
            raise SystemExit(f"summary.py: {doc} has no block '{name}'")
        text = pattern.sub(lambda m: m.group(1) + body.rstrip("\n") + "\n" + m.group(2), text)
    doc.write_text(text)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", type=Path, help="the results directory")
    parser.add_argument("--doc", type=Path, help="a document whose blocks to replace")
    args = parser.parse_args()
    blocks = {"environment": environment_block(args.out)}
    error = common.fit_sample_cost(common.read_csv(args.out / "error.csv"))
    if error:
        gaps = limit_classes(common.read_csv(args.out / "limits.csv"))
        blocks["error"] = error_tables(error, gaps)
        blocks["time_to_error"] = time_to_error_table(error, gaps)
        blocks["limits"] = limits_table(gaps)
        blocks["sample_cost"] = sample_cost_table(error)
    render_cost = common.read_csv(args.out / "render_cost.csv")
    if render_cost:
        blocks["render_cost"] = render_cost_table(render_cost)
    eval_cost = common.read_csv(args.out / "eval_cost.csv")
    if eval_cost:
        blocks["eval_cost"] = eval_cost_table(eval_cost)
    throughput = common.read_csv(args.out / "throughput.csv")
    if throughput:
        blocks["throughput"] = throughput_table(throughput[0])
    summary = "\n".join(f"<!-- generated: {n} -->\n{b.rstrip()}\n<!-- end: {n} -->\n"
                        for n, b in blocks.items())
    (args.out / "summary.md").write_text(summary)
    if args.doc:
        splice(args.doc, blocks)
    common.say("summary.py: wrote", str(args.out / "summary.md")
               + (f" and the tables of {args.doc}" if args.doc else ""))


if __name__ == "__main__":
    main()
