#!/usr/bin/env bash
# The path-log size study in one command: build, render the sweep, re-key, compare with deep
# OpenEXR and other encodings, damage files, plot; figures in results/log_size/, charts copied
# to docs/images/.
#
#   bench/log_size/run.sh            # everything from scratch (about 25 min on 2 busy cores)
#   bench/log_size/run.sh --resume   # reuse renders already in results/log_size/runs/
#
# Environment: LPE_LOG_SIZE_BUILD (build directory, default build/log_size), LPE_VENV (a venv
# with matplotlib, made if missing; default /tmp/venv), LPE_LOG_SIZE_ARGS (extra sweep.py
# flags, e.g. "--spp 16,64 --ks 1,4,full" for a quick look).
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
build="${LPE_LOG_SIZE_BUILD:-$root/build/log_size}"
venv="${LPE_VENV:-/tmp/venv}"
out="$root/results/log_size"
resume=""
if [[ "${1:-}" == "--resume" ]]; then
    resume="--resume"
elif [[ $# -gt 0 ]]; then
    echo "usage: bench/log_size/run.sh [--resume]" >&2
    exit 2
fi

echo "== build ($build)"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DLPE_BUILD_TESTS=OFF \
    -DLPE_BUILD_BENCH=ON >/dev/null
cmake --build "$build" -j 2 --target lpe-render lpe-comp deep_exr_compare
compare="$build/bench/log_size/deep_exr_compare"

if [[ -z "$resume" ]]; then
    rm -rf "$out"
fi
mkdir -p "$out"
{
    echo "date: $(date -u +%Y-%m-%dT%H:%M:%SZ)"
    echo "commit: $(git -C "$root" rev-parse HEAD) ($(git -C "$root" status --short | wc -l) files changed)"
    echo "cpu: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ //'), $(nproc) cores"
    echo "load: $(cut -d' ' -f1-3 /proc/loadavg)"
} >"$out/environment.txt"

echo "== sweep: renders, lpe-comp info and eval"
# shellcheck disable=SC2086  # LPE_LOG_SIZE_ARGS is a list of flags
python3 "$here/sweep.py" --build "$build" --out "$out" $resume ${LPE_LOG_SIZE_ARGS:-}

echo "== key study: the full-signature logs re-keyed"
python3 "$here/key_study.py" --out "$out"

echo "== deep OpenEXR against .lpl on the kept logs"
"$compare" --header >"$out/deep_exr.csv"
for log in "$out"/logs/size_*.lpl; do
    scratch="$(mktemp -d)"
    "$compare" --repeat 3 "$log" "$scratch" >>"$out/deep_exr.csv"
    # The default-K log of the room at depth 16 is also damaged on purpose, in all three forms.
    if [[ "$(basename "$log")" == size_cornell_s1024_d16_k4.lpl ]]; then
        mkdir -p "$out/damaged"
        cp "$scratch"/compare.lpl "$scratch"/compare_deep-exr-*.exr "$out/damaged/"
    fi
    rm -rf "$scratch"
done

echo "== other encodings of the pixel bands"
python3 "$here/encoding_study.py" --out "$out" "$out"/logs/size_*_s1024_*_k4.lpl \
    "$out"/logs/size_*_s1024_*_kfull.lpl

echo "== damage: flipped bytes and truncations"
rm -f "$out/corruption.csv"
if [[ -d "$out/damaged" ]]; then
    python3 "$here/corrupt_study.py" --tool "$compare" --flips 100 --truncations 20 \
        --csv "$out/corruption.csv" "$out"/damaged/*
fi

echo "== plots"
if [[ ! -x "$venv/bin/python" ]] || ! "$venv/bin/python" -c "import matplotlib" 2>/dev/null; then
    python3 -m venv "$venv"
    "$venv/bin/pip" install --quiet matplotlib
fi
"$venv/bin/python" "$here/plot.py" "$out"
mkdir -p "$root/docs/images"
for png in entries bytes key_study; do
    cp "$out/$png.png" "$root/docs/images/pathlog_$png.png"
done
echo "run.sh: results in ${out#"$root"/}, charts in docs/images/pathlog_*.png"
