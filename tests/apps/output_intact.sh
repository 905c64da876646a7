#!/usr/bin/env bash
# A failed render leaves an earlier output untouched and no temporary file beside it:
#   output_intact.sh LPE_RENDER BAD_SCENE
set -u
render=$1
scene=$2
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
echo "an earlier render" >"$dir/out.exr"
"$render" "$scene" -o "$dir/out.exr" --res 8x8 --spp 1 -q 2>/dev/null
status=$?
if [[ $status -ne 2 ]]; then
    echo "expected exit status 2 for a bad scene, got $status"
    exit 1
fi
if [[ "$(cat "$dir/out.exr")" != "an earlier render" ]]; then
    echo "the earlier output was changed"
    exit 1
fi
if [[ $(ls -A "$dir" | wc -l) -ne 1 ]]; then
    echo "files left behind:" $(ls -A "$dir")
    exit 1
fi
# A render into a directory that does not exist fails cleanly too (exit 1, nothing written).
"$render" "$(dirname "$0")/../../examples/furnace/furnace.gltf" -o "$dir/missing/out.exr" --res 8x8 --spp 1 -q 2>/dev/null
status=$?
if [[ $status -ne 1 || -e "$dir/missing" ]]; then
    echo "writing into a missing directory: exit status $status"
    exit 1
fi
echo "earlier output intact, nothing left behind"
