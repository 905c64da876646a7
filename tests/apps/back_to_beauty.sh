#!/usr/bin/env bash
# Independent back-to-beauty check with oiiotool: the sum of the named layers of a multi-layer
# EXR equals its beauty (R G B) to within a tolerance.
#   back_to_beauty.sh LAYERS.exr TOLERANCE LAYER...
set -euo pipefail
file=$1
tolerance=$2
shift 2
args=("$file" --ch "R=$1.R,G=$1.G,B=$1.B")
shift
for layer in "$@"; do
    args+=("$file" --ch "R=$layer.R,G=$layer.G,B=$layer.B" --add)
done
args+=("$file" --ch R,G,B --fail "$tolerance" --warn "$tolerance" --diff)
oiiotool "${args[@]}"
