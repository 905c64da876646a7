#!/usr/bin/env bash
# The main job on the bundled example: install what is missing, build, prove with the automata
# (no render needed) that a set of AOVs partitions the beauty, render the example room once with
# a path log, evaluate those AOVs from the log (no re-render), and check independently with
# oiiotool that the layers add back up to the beauty.
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/setup.sh
cmake --preset release >/dev/null
cmake --build --preset release --target lpe-comp lpe-render
bin=build/release/apps
example=examples/beauty_partition
out=build/demo
mkdir -p "$out"

echo
echo "== V-Ray's render-element expressions: disjoint, but do they cover the beauty?"
"$bin/lpe-comp/lpe-comp" check --aov-file "$example/vray_render_elements.txt" || true
echo
echo "== The example's AOV set ($example/aovs.txt): a partition of the beauty"
"$bin/lpe-comp/lpe-comp" check --aov-file "$example/aovs.txt"
echo
echo "== Rendering examples/cornell once, with a path log"
"$bin/lpe-render/lpe-render" examples/cornell/cornell.gltf -o "$out/cornell.exr" --res 256x256 --spp 64 \
    --log "$out/cornell.lpl"
"$bin/lpe-comp/lpe-comp" info "$out/cornell.lpl" | sed -n 1,9p
echo
echo "== The layers, evaluated from the log (a new AOV costs an evaluation, not a render)"
"$bin/lpe-comp/lpe-comp" eval "$out/cornell.lpl" --aov-file "$example/aovs.txt" \
    --preset gi_environment --aov "coat=C<R[GS]'mcoat'>.*" -o "$out/layers.exr"
echo
echo "== Back to beauty, checked by oiiotool: sum of the partition's layers minus the beauty"
bash tests/apps/back_to_beauty.sh "$out/layers.exr" 1e-4 emission lighting gi specular reflection refraction sss
oiiotool "$out/layers.exr" --ch R,G,B --colorconvert linear sRGB -d uint8 -o "$out/beauty.png"
echo "wrote $out/cornell.exr (render), $out/cornell.lpl (path log), $out/layers.exr (layers), $out/beauty.png"
