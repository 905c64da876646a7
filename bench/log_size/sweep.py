#!/usr/bin/env python3
"""Render the examples with a path log over samples, depths and K; record size and certification.

Each render is one lpe-render call with --log; lpe-comp --json info gives the entries per pixel
and the bytes per pixel, lpe-comp --json eval certifies every expression of V-Ray's page and the
deep patterns. Besides the size study (Russian roulette from vertex 5, the default) it renders
the Cornell crop with other roulette starts (study "roulette"), and rewrites every K = 6 log at
lower precisions (lpe-comp merge --log-mantissa-bits B: the bytes a render at B writes) for
their bytes per pixel. Writes log_size.csv (one row per render) and certification.csv (one row
per render and expression) into the output directory. Standard library only.
"""

import argparse
import csv
import json
import os
import resource
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent

SCENES = {
    "cornell": ROOT / "examples" / "cornell" / "cornell.gltf",
    "mirror": ROOT / "examples" / "mirror" / "mirror.gltf",
}
# The 48x48 window of the size study in the 256x256 frame: the centre of the room; for mirror,
# whose centre sees nothing (no environment), the lit floor below it.
CROPS = {"cornell": "104,104,152,152", "mirror": "104,200,152,248"}
# lpe-render's default --roulette-start; the size study's renders use it.
DEFAULT_ROULETTE = 5

SIZE_FIELDS = [
    "study", "scene", "res", "window", "spp", "max_depth", "k", "k_value", "roulette_start",
    "render_seconds", "render_cpu_seconds", "relative_variance", "eval_seconds", "keys", "exact_keys", "entries",
    "entries_mean", "entries_p95", "entries_max", "bytes", "bytes_per_pixel",
    "vray_exact", "vray_total", "vray_ambiguous", "deep5_exact",
    "deep5_ambiguous_of_beauty", "deep6_exact", "deep6_ambiguous_of_beauty",
    "image_sha1",
]
CERT_FIELDS = [
    "study", "scene", "window", "spp", "max_depth", "k", "name", "expression",
    "exact", "ambiguous_keys", "ambiguous_fraction_of_aov",
    "ambiguous_fraction_of_beauty",
]


def parse_args():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--build", type=Path, required=True,
                        help="build directory holding apps/lpe-render and apps/lpe-comp")
    parser.add_argument("--out", type=Path, required=True,
                        help="output directory (results/log_size)")
    parser.add_argument("--scenes", default="cornell,mirror")
    parser.add_argument("--spp", default="16,64,256,1024")
    parser.add_argument("--depths", default="8,16")
    parser.add_argument("--ks", default="1,2,3,4,5,6,full")
    parser.add_argument("--res", default="256x256")
    parser.add_argument("--cert-spp", default="16,64",
                        help="spp of the full-frame certification study of cornell")
    parser.add_argument("--threads", default="1",
                        help="render threads (1 keeps timings comparable on a shared box)")
    parser.add_argument("--keep-logs-spp", type=int, default=1024,
                        help="keep the .lpl files of this spp (the deep EXR comparison); "
                             "the full-signature logs are always kept")
    parser.add_argument("--roulette-starts", default="3,4",
                        help="other --roulette-start values to render the Cornell crop with "
                             "(study 'roulette'; empty: none)")
    parser.add_argument("--roulette-ks", default="6,full",
                        help="K values of the roulette study's renders")
    parser.add_argument("--mantissa-bits", default="16,12",
                        help="precisions each K = 6 log is rewritten at for its bytes per pixel")
    parser.add_argument("--resume", action="store_true",
                        help="reuse the cached result of a render already done")
    return parser.parse_args()


def run(command, cpu=None):
    """Runs a command; returns (stdout, seconds) or exits with its stderr. With `cpu` (a list),
    appends the command's user + system CPU seconds to it."""
    start = time.monotonic()
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    result = subprocess.run(command, capture_output=True, text=True, check=False)
    seconds = time.monotonic() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if cpu is not None:
        cpu.append(after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime)
    if result.returncode != 0:
        sys.exit("sweep.py: failed: " + " ".join(map(str, command)) + "\n" + result.stderr)
    return result.stdout, seconds


def relative_variance(path):
    """The crop's mean variance of the pixel means over its squared mean (R, G, B summed): the
    noise the render left, which times its CPU time is inverse to its efficiency."""
    stdout, _ = run(["oiiotool", "--stats", path])
    averages = [float(v) for v in stdout.split("Stats Avg:")[1].split("(float)")[0].split()]
    # Channels R G B A variance.R variance.G variance.B (lpe-render --variance).
    mean, variance = sum(averages[0:3]), sum(averages[4:7])
    return variance / (mean * mean) if mean > 0 else 0.0


def reduced_bytes_per_pixel(comp, log, bits):
    """Bytes per pixel of the log rewritten with its values rounded to `bits` mantissa bits."""
    reduced = log.with_name(log.stem + f"_m{bits}.lpl")
    run([comp, "merge", log, "-o", reduced, "--log-mantissa-bits", str(bits)])
    info = json.loads(run([comp, "--json", "info", reduced])[0])
    reduced.unlink()
    return info["bytes_per_pixel"]


def eval_log(comp, log, aov_file):
    stdout, seconds = run([comp, "--json", "eval", log, "--aov-file", aov_file])
    return json.loads(stdout)["aovs"], seconds


def pixel_sha1(path):
    """The SHA-1 of an image's pixels (the EXR's header holds the time of the render)."""
    stdout, _ = run(["oiiotool", "--hash", "--info", path])
    return stdout.split("SHA-1:")[1].split()[0]


def one_render(args, tools, job):
    """Renders one configuration; returns (size row, certification rows)."""
    render, comp = tools
    scene, study, crop, spp, depth, k, roulette = job
    k_value = depth if k == "full" else (None if k == "none" else int(k))
    stem = f"{study}_{scene}_s{spp}_d{depth}_k{k}"
    if roulette != DEFAULT_ROULETTE:
        stem += f"_r{roulette}"
    cache = args.out / "runs" / (stem + ".json")
    if args.resume and cache.exists():
        return json.loads(cache.read_text())
    logs = args.out / "logs"
    image = logs / (stem + ".exr")
    log = logs / (stem + ".lpl")
    command = [render, SCENES[scene], "-o", image, "--res", args.res, "--spp", str(spp),
               "--max-depth", str(depth), "--threads", args.threads, "-q",
               "--roulette-start", str(roulette), "--variance"]  # variance: the noise left
    if crop:
        command += ["--crop", crop]
    if k_value is not None:
        command += ["--log", log, "--log-prefix", str(k_value)]
    cpu = []
    _, render_seconds = run(command, cpu)
    row = {"study": study, "scene": scene, "res": args.res, "window": crop or "full",
           "spp": spp, "max_depth": depth, "k": k, "k_value": k_value,
           "roulette_start": roulette, "render_seconds": round(render_seconds, 3),
           "render_cpu_seconds": round(cpu[0], 3), "image_sha1": pixel_sha1(image)}
    if k_value is None:
        row["relative_variance"] = f"{relative_variance(image):.6e}"
    image.unlink()
    certification = []
    if k_value is not None:
        info = json.loads(run([comp, "--json", "info", log])[0])
        row.update({
            "keys": info["keys"], "exact_keys": info["exact_keys"],
            "entries": info["entries"],
            "entries_mean": info["entries_per_pixel"]["mean"],
            "entries_p95": info["entries_per_pixel"]["p95"],
            "entries_max": info["entries_per_pixel"]["max"],
            "bytes": info["bytes"], "bytes_per_pixel": info["bytes_per_pixel"],
        })
        if k == "6" and study != "certification":
            for bits in mantissa_bits(args):
                row[f"bytes_per_pixel_m{bits}"] = reduced_bytes_per_pixel(comp, log, bits)
        vray, vray_seconds = eval_log(comp, log, HERE / "vray_expressions.txt")
        deep, deep_seconds = eval_log(comp, log, HERE / "deep_expressions.txt")
        row["eval_seconds"] = round(vray_seconds, 3)
        row["vray_exact"] = sum(a["exact"] for a in vray)
        row["vray_total"] = len(vray)
        row["vray_ambiguous"] = " ".join(a["expression"] for a in vray if not a["exact"])
        for a in deep:
            row[a["name"] + "_exact"] = a["exact"]
            row[a["name"] + "_ambiguous_of_beauty"] = a["ambiguous_fraction_of_beauty"]
        for a in vray + deep:
            certification.append({
                "study": study, "scene": scene, "window": crop or "full", "spp": spp,
                "max_depth": depth, "k": k, "name": a["name"], "expression": a["expression"],
                "exact": a["exact"], "ambiguous_keys": a["ambiguous_keys"],
                "ambiguous_fraction_of_aov": a["ambiguous_fraction_of_aov"],
                "ambiguous_fraction_of_beauty": a["ambiguous_fraction_of_beauty"],
            })
        # key_study.py re-keys the full-signature logs; deep_exr_compare reads the 1024-spp ones.
        if k != "full" and (study != "size" or spp != args.keep_logs_spp):
            log.unlink()
    result = [row, certification]
    cache.write_text(json.dumps(result))
    return result


def mantissa_bits(args):
    return [int(b) for b in args.mantissa_bits.split(",") if b]


def jobs(args):
    """The size study over the crop, the Cornell crop at other roulette starts, then the
    full-frame certification study of cornell."""
    spps = [int(s) for s in args.spp.split(",")]
    depths = [int(d) for d in args.depths.split(",")]
    ks = args.ks.split(",")
    for scene in args.scenes.split(","):
        for depth in depths:
            for spp in spps:
                for k in ["none"] + ks:
                    yield scene, "size", CROPS[scene], spp, depth, k, DEFAULT_ROULETTE
    for roulette in [int(r) for r in args.roulette_starts.split(",") if r]:
        for depth in depths:
            for spp in spps:
                for k in ["none"] + args.roulette_ks.split(","):
                    yield "cornell", "roulette", CROPS["cornell"], spp, depth, k, roulette
    for spp in [int(s) for s in args.cert_spp.split(",") if s]:
        for depth in depths:
            for k in ks:
                yield "cornell", "certification", "", spp, depth, k, DEFAULT_ROULETTE


def write_csv(path, fields, rows):
    with open(path, "w", newline="", encoding="utf-8") as out:
        writer = csv.DictWriter(out, fieldnames=fields)
        writer.writeheader()
        writer.writerows(rows)


def main():
    args = parse_args()
    apps = args.build / "apps"
    tools = (apps / "lpe-render" / "lpe-render", apps / "lpe-comp" / "lpe-comp")
    for sub in ("logs", "runs"):
        (args.out / sub).mkdir(parents=True, exist_ok=True)
    size_rows, cert_rows = [], []
    all_jobs = list(jobs(args))
    for n, job in enumerate(all_jobs, 1):
        row, certification = one_render(args, tools, job)
        size_rows.append(row)
        cert_rows.extend(certification)
        print(f"[{n}/{len(all_jobs)}] {row['study']} {row['scene']} spp {row['spp']} "
              f"depth {row['max_depth']} K {row['k']} roulette {row['roulette_start']}: "
              f"{row['render_seconds']} s, "
              f"entries/px {row.get('entries_mean', '-')}, "
              f"B/px {row.get('bytes_per_pixel', '-')}, "
              f"V-Ray exact {row.get('vray_exact', '-')}/{row.get('vray_total', '-')}",
              flush=True)
    fields = SIZE_FIELDS + [f"bytes_per_pixel_m{bits}" for bits in mantissa_bits(args)]
    write_csv(args.out / "log_size.csv", fields, size_rows)
    write_csv(args.out / "certification.csv", CERT_FIELDS, cert_rows)
    print("sweep.py: wrote", os.path.relpath(args.out / "log_size.csv", ROOT), "and",
          os.path.relpath(args.out / "certification.csv", ROOT))


if __name__ == "__main__":
    main()
