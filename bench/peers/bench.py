#!/usr/bin/env python3
"""Time to equal error on one Cornell box: lpe-render against Mitsuba 3 and Blender Cycles.

    python bench.py --lpe build/peers/apps/lpe-render/lpe-render --out results/peers

Run by run.sh inside the peers venv (numpy, matplotlib, mitsuba, bpy). Steps:
  1. cornell_scene.py writes the scene: glTF for lpe, PLY for Mitsuba; Cycles builds its own
     meshes from the same description.
  2. Each renderer renders its own converged reference, as two halves with independent seeds;
     the halves give the reference's own noise, which is taken out of every error below.
     The references are also compared with each other (agreement.csv).
  3. Each renderer renders the same ladder of sample counts, `--repeats` times, interleaved
     (repeat, then sample count, then renderer, the renderer order turning each time), so a
     change in the machine's load falls on all three alike. Each render is timed alone: wall
     and CPU seconds, and the machine's load around it.
  4. Relative RMSE against the renderer's own reference: sqrt(mean((x - r)^2 / (r^2 + 0.01)))
     over pixels and channels (the plain RMSE / mean goes to renders.csv too, as nrmse); the
     medians over repeats; the time and sample count to 5 % and 2 % by log-log interpolation,
     for the whole call (wall, CPU) and with the fixed cost of a call fitted out (a line
     t = t0 + b * spp through the medians: render-only = b * spp).

Writes OUT/renders.csv, agreement.csv, time_to_error.csv, ratios.csv, references.csv,
table.md, versions.json and rmse_vs_time.png, and prints the table. Renders go to OUT/renders/
(EXR), never into the repository. --analyse-only redoes the tables and chart from renders.csv
and the reference EXRs without rendering; --reuse-refs keeps reference EXRs already there.
"""

import argparse
import csv
import json
import math
import os
import subprocess
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.dont_write_bytecode = True  # no __pycache__ in the source tree
os.environ["PYTHONDONTWRITEBYTECODE"] = "1"  # nor from the workers

import cornell_scene  # noqa: E402
from report import report  # noqa: E402

PEERS = ("mitsuba", "cycles")
kEpsilon = 1e-2  # relative MSE denominator r^2 + eps, as in Rousselle et al. 2011


# ---------------------------------------------------------------------------------------------
# Images and errors

def read_exr(path):
    import mitsuba as mi  # only its EXR reader; the variant does not matter
    if mi.variant() is None:
        mi.set_variant("scalar_rgb")
    return np.array(mi.Bitmap(path), dtype=np.float64)[..., :3]


def rel_mse(x, ref):
    """Mean over pixels and channels of (x - ref)^2 / (ref^2 + eps)."""
    return float(np.mean((x - ref) ** 2 / (ref ** 2 + kEpsilon)))


def nrmse_sq(x, ref):
    """(RMSE / mean of ref)^2: the plain normalised error, insensitive to dark pixels."""
    return float(np.mean((x - ref) ** 2) / np.mean(ref) ** 2)


# ---------------------------------------------------------------------------------------------
# Machine load: busy share of all cores over an interval, from /proc/stat

def cpu_jiffies():
    with open("/proc/stat") as f:
        v = [int(x) for x in f.readline().split()[1:]]
    idle = v[3] + v[4]
    return sum(v) - idle, sum(v)


def loadavg():
    with open("/proc/loadavg") as f:
        return float(f.read().split()[0])


# ---------------------------------------------------------------------------------------------
# Renderers: lpe as one process per render, Mitsuba and Cycles as workers fed on stdin

class Worker:
    def __init__(self, name, argv, log_path):
        self.name = name
        self.log = open(log_path, "w")
        self.proc = subprocess.Popen(argv, stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                     stderr=self.log, text=True, bufsize=1)
        self.info = self._answer()

    def _answer(self):
        for line in self.proc.stdout:
            if line.startswith("@@result "):
                return json.loads(line[len("@@result "):])
            self.log.write(line)
        raise RuntimeError("%s worker stopped; see %s" % (self.name, self.log.name))

    def render(self, spp, seed, out, passes=1):
        self.proc.stdin.write(json.dumps({"spp": spp, "seed": seed, "out": out,
                                          "passes": passes}) + "\n")
        self.proc.stdin.flush()
        return self._answer()

    def close(self):
        self.proc.stdin.close()
        self.proc.wait()
        self.log.close()


class Lpe:
    def __init__(self, binary, scene, args):
        self.binary, self.scene, self.args = binary, scene, args
        out = subprocess.run([binary, "--version"], capture_output=True, text=True)
        self.info = {"renderer": "lpe", "version": out.stdout.strip()}

    def render(self, spp, seed, out, passes=1):
        del passes
        argv = [self.binary, self.scene, "-o", out, "--res", "%dx%d" % (self.args.res,
                                                                          self.args.res),
                "--spp", str(spp), "--integrator", "mis",
                "--max-depth", str(cornell_scene.kMaxBounces),
                "--threads", str(self.args.threads), "--seed", str(seed)]
        w0 = time.perf_counter()
        proc = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                                text=True)
        _, status, usage = os.wait4(proc.pid, 0)
        wall = time.perf_counter() - w0
        err = proc.stderr.read()
        proc.returncode = os.waitstatus_to_exitcode(status)
        if proc.returncode != 0:
            raise RuntimeError("lpe-render failed: %s\n%s" % (" ".join(argv), err))
        # lpe-render's own timer starts after the glTF load and includes the BVH build.
        inner = None
        for line in err.splitlines():
            if " rays in " in line:
                inner = line.split(" rays in ")[1].split()[0]
        return {"spp": spp, "seed": seed, "out": out, "wall": wall,
                "cpu": usage.ru_utime + usage.ru_stime, "lpe_reported": inner}


def timed(renderer, spp, seed, out, passes=1):
    busy0, total0 = cpu_jiffies()
    la0 = loadavg()
    r = renderer.render(spp, seed, out, passes)
    busy1, total1 = cpu_jiffies()
    r["machine_busy"] = (busy1 - busy0) / max(1, total1 - total0)  # share of all cores
    r["loadavg"] = 0.5 * (la0 + loadavg())
    return r


# ---------------------------------------------------------------------------------------------

def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--lpe", required=True, help="the lpe-render binary")
    ap.add_argument("--out", required=True, help="results folder (gitignored)")
    ap.add_argument("--res", type=int, default=128, help="square image side in pixels")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--spp", default="4,8,16,32,64,128,256,512,1024",
                    help="the ladder of sample counts")
    ap.add_argument("--ref-spp", type=int, default=16384, help="reference sample count")
    ap.add_argument("--mitsuba-variant", default="llvm_ad_rgb")
    ap.add_argument("--mitsuba-sampler", default="independent",
                    help="Mitsuba's sampler: independent (its default), multijitter, ldsampler, ...")
    ap.add_argument("--reuse-refs", action="store_true", help="keep existing reference EXRs")
    ap.add_argument("--analyse-only", action="store_true",
                    help="render nothing: redo the tables and chart from OUT/renders.csv and the "
                    "reference EXRs")
    ap.add_argument("--lpe-alt", help="a second lpe-render binary (a candidate fix), measured "
                    "in the same run as 'lpe_alt'")
    args = ap.parse_args()

    out = os.path.abspath(args.out)
    renders_dir = os.path.join(out, "renders")
    scene_dir = os.path.join(out, "scene")
    os.makedirs(renders_dir, exist_ok=True)
    cornell_scene.write_all(scene_dir)
    py = sys.executable
    ladder = [int(s) for s in args.spp.split(",")]

    if args.analyse_only:
        with open(os.path.join(out, "renders.csv")) as f:
            rows = list(csv.DictReader(f))
        for r in rows:
            for k in ("repeat", "spp"):
                r[k] = int(r[k])
            for k in ("wall_s", "cpu_s", "rel_rmse", "nrmse", "machine_busy", "loadavg"):
                r[k] = float(r[k])
        names = list(dict.fromkeys(r["renderer"] for r in rows))
        lpes = [k for k in names if k.startswith("lpe")]
        RENDERERS = tuple(lpes) + PEERS
        ladder = sorted({r["spp"] for r in rows})
        args.repeats = 1 + max(r["repeat"] for r in rows)
        args.reuse_refs = True
        renderers = {}
    else:
        rows = None
        renderers, lpes, RENDERERS = start_renderers(args, out, scene_dir)

    # -- references: two halves each --------------------------------------------------------
    refs, ref_noise, ref_rows = reference_images(args, renderers, RENDERERS, renders_dir)
    if ref_rows:
        with open(os.path.join(out, "references.csv"), "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(ref_rows[0].keys()))
            w.writeheader()
            w.writerows(ref_rows)

    # -- agreement between the references ---------------------------------------------------
    agreement = agreement_rows(args, refs, ref_noise, RENDERERS)
    with open(os.path.join(out, "agreement.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(agreement[0].keys()))
        w.writeheader()
        w.writerows(agreement)

    # -- the sweep --------------------------------------------------------------------------
    if rows is None:
        rows = sweep(args, renderers, RENDERERS, ladder, refs, ref_noise, renders_dir)
        for v in renderers.values():
            if isinstance(v, Worker):
                v.close()
        with open(os.path.join(out, "renders.csv"), "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
            w.writeheader()
            w.writerows(rows)
    report(args, out, rows, RENDERERS, lpes, PEERS, ladder, agreement)


def start_renderers(args, out, scene_dir):
    py = sys.executable
    print("peers: starting workers (scene in %s)" % scene_dir, flush=True)
    gltf = os.path.join(scene_dir, "cornell_peers.gltf")
    renderers = {
        "lpe": Lpe(os.path.abspath(args.lpe), gltf, args),
        "mitsuba": Worker("mitsuba", [py, os.path.join(HERE, "render_mitsuba.py"), scene_dir,
                                      str(args.res), str(args.res), str(args.threads),
                                      args.mitsuba_variant, args.mitsuba_sampler],
                          os.path.join(out, "mitsuba.log")),
        # Cycles counts bounces after the first hit: D scattering vertices are D - 1 bounces.
        "cycles": Worker("cycles", [py, os.path.join(HERE, "render_cycles.py"), scene_dir,
                                    str(args.res), str(args.res), str(args.threads),
                                    str(cornell_scene.kMaxBounces - 1)],
                         os.path.join(out, "cycles.log")),
    }
    if args.lpe_alt:
        renderers["lpe_alt"] = Lpe(os.path.abspath(args.lpe_alt), gltf, args)
    lpes = [k for k in renderers if k.startswith("lpe")]
    RENDERERS = tuple(lpes) + PEERS
    info = {k: v.info for k, v in renderers.items()}
    with open(os.path.join(out, "versions.json"), "w") as f:
        json.dump(info, f, indent=2)
    return renderers, lpes, RENDERERS


def reference_images(args, renderers, RENDERERS, renders_dir):
    refs, ref_noise, ref_rows = {}, {}, []
    for name in RENDERERS:
        halves = []
        for h in (0, 1):
            path = os.path.join(renders_dir, "%s_ref_%d.exr" % (name, h))
            if not (args.reuse_refs and os.path.exists(path)):
                r = timed(renderers[name], args.ref_spp // 2, 900001 + h, path,
                          passes=max(1, args.ref_spp // 2 // 256))
                ref_rows.append(dict(renderer=name, half=h, **{k: r[k] for k in
                                                              ("spp", "wall", "cpu")}))
                print("peers: %-7s reference half %d: %d spp in %.1f s" %
                      (name, h, r["spp"], r["wall"]), flush=True)
            halves.append(read_exr(path))
        refs[name] = 0.5 * (halves[0] + halves[1])
        # Var(A - B) = 2 var(half) and var(ref) = var(half) / 2: the reference's own error^2
        # is a quarter of the halves' difference^2.
        ref_noise[name] = {"rel_mse": rel_mse(halves[0], halves[1]) / 4,
                           "nrmse_sq": nrmse_sq(halves[0], halves[1]) / 4}
    return refs, ref_noise, ref_rows


def agreement_rows(args, refs, ref_noise, RENDERERS):
    agreement = []
    block = max(1, args.res // 16)

    def blocks(img):
        n = args.res // block
        return img[:n * block, :n * block].reshape(n, block, n, block, 3).mean(axis=(1, 3))

    pairs = [(a, b) for i, a in enumerate(RENDERERS) for b in RENDERERS[i + 1:]]
    for a, b in pairs:
        ra, rb = refs[a], refs[b]
        noise = ref_noise[a]["rel_mse"] + ref_noise[b]["rel_mse"]
        ba, bb = blocks(ra), blocks(rb)
        agreement.append({
            "a": a, "b": b,
            "mean_ratio": float(ra.mean() / rb.mean()),
            "mean_ratio_rgb": " ".join("%.4f" % (ra[..., c].mean() / rb[..., c].mean())
                                       for c in range(3)),
            "block_mean_abs_rel_diff": float(np.mean(np.abs(ba - bb) / (0.5 * (ba + bb)))),
            "block_max_abs_rel_diff": float(np.max(np.abs(ba - bb) / (0.5 * (ba + bb)))),
            "rel_rmse": math.sqrt(rel_mse(ra, rb)),
            "rel_rmse_noise_only": math.sqrt(noise),
        })
    return agreement


def sweep(args, renderers, RENDERERS, ladder, refs, ref_noise, renders_dir):
    rows = []
    turn = 0
    for rep in range(args.repeats):
        for spp in ladder:
            n = len(RENDERERS)
            order = RENDERERS[turn % n:] + RENDERERS[:turn % n]
            turn += 1
            for name in order:
                seed = 1 + rep * 1000 + spp
                path = os.path.join(renders_dir, "%s_%d_%d.exr" % (name, spp, rep))
                r = timed(renderers[name], spp, seed, path)
                img = read_exr(path)
                e = max(rel_mse(img, refs[name]) - ref_noise[name]["rel_mse"], 1e-12)
                n = max(nrmse_sq(img, refs[name]) - ref_noise[name]["nrmse_sq"], 1e-12)
                row = {"renderer": name, "repeat": rep, "spp": spp, "wall_s": r["wall"],
                       "cpu_s": r["cpu"], "rel_rmse": math.sqrt(e), "nrmse": math.sqrt(n),
                       "machine_busy": r["machine_busy"], "loadavg": r["loadavg"],
                       "lpe_reported": r.get("lpe_reported")}
                rows.append(row)
                print("peers: rep %d %-7s %5d spp  wall %7.2f s  cpu %7.2f s  relRMSE %.4f  "
                      "busy %3.0f%%  load %.1f" % (rep, name, spp, r["wall"], r["cpu"],
                                                   row["rel_rmse"], 100 * r["machine_busy"],
                                                   r["loadavg"]), flush=True)
    return rows


if __name__ == "__main__":
    main()
