#!/usr/bin/env python3
"""Render the examples with a path log over samples, depths and K; record size and certification.

Each render is one lpe-render call with --log; lpe-comp --json info gives the entries per pixel
and the bytes per pixel, lpe-comp --json eval certifies every expression of V-Ray's page and the
deep patterns. Writes log_size.csv (one row per render) and certification.csv (one row per
render and expression) into the output directory. Standard library only.
"""

import argparse
import csv
import json
import os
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

SIZE_FIELDS = [
    "study", "scene", "res", "window", "spp", "max_depth", "k", "k_value",
    "render_seconds", "eval_seconds", "keys", "exact_keys", "entries",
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
    parser.add_argument("--resume", action="store_true",
                        help="reuse the cached result of a render already done")
    return parser.parse_args()


def run(command):
    """Runs a command; returns (stdout, seconds) or exits with its stderr."""
    start = time.monotonic()
    result = subprocess.run(command, capture_output=True, text=True, check=False)
    seconds = time.monotonic() - start
    if result.returncode != 0:
        sys.exit("sweep.py: failed: " + " ".join(map(str, command)) + "\n" + result.stderr)
    return result.stdout, seconds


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
    scene, study, crop, spp, depth, k = job
    k_value = depth if k == "full" else (None if k == "none" else int(k))
    stem = f"{study}_{scene}_s{spp}_d{depth}_k{k}"
    cache = args.out / "runs" / (stem + ".json")
    if args.resume and cache.exists():
        return json.loads(cache.read_text())
    logs = args.out / "logs"
    image = logs / (stem + ".exr")
    log = logs / (stem + ".lpl")
    command = [render, SCENES[scene], "-o", image, "--res", args.res, "--spp", str(spp),
               "--max-depth", str(depth), "--threads", args.threads, "-q"]
    if crop:
        command += ["--crop", crop]
    if k_value is not None:
        command += ["--log", log, "--log-prefix", str(k_value)]
    _, render_seconds = run(command)
    row = {"study": study, "scene": scene, "res": args.res, "window": crop or "full",
           "spp": spp, "max_depth": depth, "k": k, "k_value": k_value,
           "render_seconds": round(render_seconds, 3), "image_sha1": pixel_sha1(image)}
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


def jobs(args):
    """The size study over the crop, then the full-frame certification study of cornell."""
    spps = [int(s) for s in args.spp.split(",")]
    depths = [int(d) for d in args.depths.split(",")]
    ks = args.ks.split(",")
    for scene in args.scenes.split(","):
        for depth in depths:
            for spp in spps:
                for k in ["none"] + ks:
                    yield scene, "size", CROPS[scene], spp, depth, k
    for spp in [int(s) for s in args.cert_spp.split(",") if s]:
        for depth in depths:
            for k in ks:
                yield "cornell", "certification", "", spp, depth, k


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
              f"depth {row['max_depth']} K {row['k']}: {row['render_seconds']} s, "
              f"entries/px {row.get('entries_mean', '-')}, "
              f"B/px {row.get('bytes_per_pixel', '-')}, "
              f"V-Ray exact {row.get('vray_exact', '-')}/{row.get('vray_total', '-')}",
              flush=True)
    write_csv(args.out / "log_size.csv", SIZE_FIELDS, size_rows)
    write_csv(args.out / "certification.csv", CERT_FIELDS, cert_rows)
    print("sweep.py: wrote", os.path.relpath(args.out / "log_size.csv", ROOT), "and",
          os.path.relpath(args.out / "certification.csv", ROOT))


if __name__ == "__main__":
    main()
