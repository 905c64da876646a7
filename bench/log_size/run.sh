#!/usr/bin/env bash
# The path-log size study in one command: build, render the sweep, re-key, compare with deep
# OpenEXR and other encodings, damage files, plot; figures in results/log_size/, charts copied
# to docs/images/ (docs/pathlog.md explains them).
#
#   bench/log_size/run.sh              # everything from scratch (about 50 min on 2 busy cores)
#   bench/log_size/run.sh --resume     # reuse renders already in results/log_size/runs/
#   bench/log_size/run.sh --from STEP  # rerun from STEP on, keeping the output directory
#                                      # (but --from sweep starts it afresh, as without flags):
#                                      # sweep, reader, keys, deep, encoding, codec, damage, plots
#                                      # (e.g. --from deep: the comparisons on the kept logs)
#
# Environment: LPE_LOG_SIZE_BUILD (build directory, default build/log_size), LPE_LOG_SIZE_OUT
# (output directory, default results/log_size; charts go to docs/images/ only for the default),
# LPE_VENV (a venv with matplotlib, made if missing; default /tmp/venv), LPE_LOG_SIZE_ARGS
# (extra sweep.py flags, e.g. "--spp 16,64 --ks 4,full --cert-spp 16" for a quick look).
set -euo pipefail
shopt -s nullglob

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
build="${LPE_LOG_SIZE_BUILD:-$root/build/log_size}"
out="${LPE_LOG_SIZE_OUT:-$root/results/log_size}"
venv="${LPE_VENV:-/tmp/venv}"
steps=(sweep reader keys deep encoding codec damage plots)
usage="usage: bench/log_size/run.sh [--resume | --from STEP] (STEP: ${steps[*]})"
resume=""
from="sweep"
if [[ "${1:-}" == "--resume" && $# -eq 1 ]]; then
    resume="--resume"
elif [[ "${1:-}" == "--from" && $# -eq 2 ]]; then
    from="$2"
    if [[ " ${steps[*]} " != *" $from "* ]]; then
        echo "run.sh: unknown step '$from'; $usage" >&2
        exit 2
    fi
    if [[ "$from" != sweep && ! -d "$out/logs" ]]; then
        echo "run.sh: --from $from needs the logs of an earlier run in $out/logs" >&2
        exit 2
    fi
elif [[ $# -gt 0 ]]; then
    echo "$usage" >&2
    exit 2
fi
# Whether STEP runs: it is --from's step or a later one.
runs() {
    local step
    for step in "${steps[@]}"; do
        [[ "$step" == "$from" ]] && return 0
        [[ "$step" == "$1" ]] && return 1
    done
    return 1
}

if [[ -z "$resume" && "$from" == sweep ]]; then
    rm -rf "$out"
fi
mkdir -p "$out"
{
    label="${resume:+resumed }"
    [[ "$from" != sweep ]] && label="from $from: "
    echo "${label}date: $(date -u +%Y-%m-%dT%H:%M:%SZ)"
    echo "commit: $(git -C "$root" rev-parse HEAD), $(git -C "$root" status --short | wc -l) paths changed"
    echo "cpu: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ //'), $(nproc) cores"
    echo "load: $(cut -d' ' -f1-3 /proc/loadavg)"
} >>"$out/environment.txt"

echo "== build ($build)"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DLPE_BUILD_TESTS=OFF \
    -DLPE_BUILD_BENCH=ON >/dev/null
cmake --build "$build" -j 2 --target lpe-render lpe-comp deep_exr_compare codec_study
compare="$build/bench/log_size/deep_exr_compare"

if runs sweep; then
    echo "== sweep: renders, lpe-comp info and eval"
    # shellcheck disable=SC2086  # LPE_LOG_SIZE_ARGS is a list of flags
    python3 "$here/sweep.py" --build "$build" --out "$out" $resume ${LPE_LOG_SIZE_ARGS:-}
fi

if runs reader; then
    echo "== the independent reader against lpe-comp info"
    python3 "$here/lpl.py" "$build/apps/lpe-comp/lpe-comp" "$out"/logs/*.lpl
fi

if runs keys; then
    echo "== key study: the full-signature logs re-keyed"
    python3 "$here/key_study.py" --out "$out"
fi

if runs deep; then
    echo "== deep OpenEXR against .lpl on the kept logs"
    "$compare" --header >"$out/deep_exr.csv"
    rm -rf "$out/damaged"
    for log in "$out"/logs/size_*.lpl; do
        scratch="$(mktemp -d)"
        "$compare" --repeat 3 "$log" "$scratch" >>"$out/deep_exr.csv"
        # The default-K (6) log of the room at depth 16 is also damaged on purpose, in all three
        # forms.
        if [[ "$(basename "$log")" == size_cornell_s1024_d16_k6.lpl ]]; then
            mkdir -p "$out/damaged"
            cp "$scratch"/compare.lpl "$scratch"/compare_deep-exr-*.exr "$out/damaged/"
        fi
        rm -rf "$scratch"
    done
fi

encode=("$out"/logs/size_*_s1024_*_k4.lpl "$out"/logs/size_*_s1024_*_kfull.lpl)
if runs encoding; then
    echo "== other encodings of the pixel bands"
    rm -f "$out/encoding.csv"
    if [[ ${#encode[@]} -gt 0 ]]; then
        python3 "$here/encoding_study.py" --out "$out" "${encode[@]}"
    fi
fi

if runs codec; then
    echo "== layouts and codecs of the pixel bands (format v2's choice)"
    if [[ ${#encode[@]} -gt 0 ]]; then
        "$build/bench/log_size/codec_study" --repeat 3 "${encode[@]}" >"$out/codec.csv"
    fi
fi

if runs damage; then
    echo "== damage: flipped bytes and truncations"
    rm -f "$out/corruption.csv" "$out/corruption_trials.csv"
    if [[ -d "$out/damaged" ]]; then
        python3 "$here/corrupt_study.py" --tool "$compare" --flips 100 --truncations 20 \
            --csv "$out/corruption.csv" "$out"/damaged/*
    fi
fi

echo "== plots and tables"
if [[ ! -x "$venv/bin/python" ]] || ! "$venv/bin/python" -c "import matplotlib" 2>/dev/null; then
    python3 -m venv "$venv"
    "$venv/bin/pip" install --quiet matplotlib
fi
"$venv/bin/python" "$here/plot.py" "$out"
python3 "$here/summary.py" "$out"
if [[ "$out" == "$root/results/log_size" ]]; then
    mkdir -p "$root/docs/images"
    for png in entries bytes roulette key_study; do
        cp "$out/$png.png" "$root/docs/images/pathlog_$png.png"
    done
fi
echo "run.sh: results in $out"
