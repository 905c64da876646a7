#!/usr/bin/env python3
"""A worker that renders the peers Cornell box with Mitsuba 3 for bench/peers/bench.py.

    python render_mitsuba.py SCENE_DIR WIDTH HEIGHT THREADS VARIANT [SAMPLER]

Loads the scene once (the PLY meshes that cornell_scene.py writes, with the materials, light and
camera of its description), then reads one JSON request a line on stdin ({spp, seed, out,
passes}) and answers each with a line "@@result {json}" on stdout: wall and CPU seconds (this
process, all threads) of `mi.render`, evaluated to the end. So a render's time includes any
kernel the LLVM back end compiles for it (Dr.Jit caches them in memory and on disk); bench.py
fits that fixed cost out. `passes` splits a large reference render to bound its memory.

Mitsuba's path tracer at its defaults otherwise: independent sampler (SAMPLER picks another of
Mitsuba's samplers, e.g. multijitter or ldsampler), Russian roulette from depth 5, MIS between
BSDF and emitter sampling.
"""

import json
import math
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.dont_write_bytecode = True  # no __pycache__ in the source tree

import cornell_scene  # noqa: E402

import drjit as dr  # noqa: E402
import mitsuba as mi  # noqa: E402


def scene_dict(scene_dir, width, height, sampler="independent"):
    cam = cornell_scene.CAMERA
    d = {
        "type": "scene",
        # Mitsuba's max_depth counts path segments: D scattering vertices are D + 1 segments.
        "integrator": {"type": "path", "max_depth": cornell_scene.kMaxBounces + 1},
        "sensor": {
            "type": "perspective",
            "fov_axis": "y",
            "fov": math.degrees(cam["yfov"]),
            "near_clip": 0.01,
            "to_world": mi.ScalarTransform4f().look_at(origin=cam["origin"], target=cam["target"],
                                                       up=cam["up"]),
            "film": {"type": "hdrfilm", "width": width, "height": height, "pixel_format": "rgb",
                     "component_format": "float32", "rfilter": {"type": "box"}},
            # Stratified samplers want squares (ldsampler: powers of 4); the count is set per
            # render by mi.render(spp=...), so this only keeps the loader from warning.
            "sampler": {"type": sampler, "sample_count": 1 if sampler == "independent" else 4},
        },
    }
    for o in cornell_scene.describe():
        if o["emitter"]:
            bsdf = {"type": "diffuse", "reflectance": {"type": "rgb", "value": [0.0, 0.0, 0.0]}}
        else:
            bsdf = {"type": "diffuse",
                    "reflectance": {"type": "rgb",
                                    "value": list(cornell_scene.MATERIALS[o["material"]])}}
        shape = {"type": "ply", "filename": os.path.join(scene_dir, o["name"] + ".ply"),
                 "face_normals": True, "bsdf": bsdf}
        if o["emitter"]:
            r = cornell_scene.kLightRadiance
            shape["emitter"] = {"type": "area", "radiance": {"type": "rgb", "value": [r, r, r]}}
        d[o["name"]] = shape
    return d


def main():
    scene_dir, width, height, threads, variant = sys.argv[1:6]
    sampler = sys.argv[6] if len(sys.argv) > 6 else "independent"
    mi.set_variant(variant)
    dr.set_thread_count(int(threads))
    w0, c0 = time.perf_counter(), time.process_time()
    scene = mi.load_dict(scene_dict(scene_dir, int(width), int(height), sampler))
    load = {"wall": time.perf_counter() - w0, "cpu": time.process_time() - c0}
    print("@@result " + json.dumps({"renderer": "mitsuba", "load": load,
                                    "version": mi.__version__, "drjit": dr.__version__,
                                    "variant": mi.variant(), "sampler": sampler}), flush=True)
    for line in sys.stdin:
        if not line.strip():
            continue
        req = json.loads(line)
        passes = req.get("passes", 1)
        w0, c0 = time.perf_counter(), time.process_time()
        total = None
        for p in range(passes):
            # Independent streams per pass: seeds never repeat across requests (bench.py).
            img = mi.render(scene, spp=req["spp"] // passes, seed=req["seed"] * 4096 + p)
            total = img if total is None else total + img
            dr.eval(total)
        if passes > 1:
            total = total / passes
            dr.eval(total)
        dr.sync_thread()
        wall, cpu = time.perf_counter() - w0, time.process_time() - c0
        mi.Bitmap(total).write(req["out"])
        print("@@result " + json.dumps({"spp": req["spp"], "seed": req["seed"], "out": req["out"],
                                        "wall": wall, "cpu": cpu}), flush=True)


if __name__ == "__main__":
    main()
