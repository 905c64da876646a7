#!/usr/bin/env bash
# The main job on the bundled example: install what is missing, build, prove with the automata
# (no render needed) that a set of AOVs partitions the beauty, then render the example room with
# those AOVs and check, independently with oiiotool, that the layers add back up to the beauty.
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
echo "== Rendering examples/cornell with those AOVs as render-time layers"
"$bin/lpe-render/lpe-render" examples/cornell/cornell.gltf -o "$out/cornell.exr" --res 256x256 --spp 64 \
    --aov-file "$example/aovs.txt"
echo
echo "== Back to beauty, checked by oiiotool: sum of the layers minus the beauty"
layers=(emission lighting gi specular reflection refraction sss)
args=("$out/cornell.exr" --ch "R=${layers[0]}.R,G=${layers[0]}.G,B=${layers[0]}.B")
for layer in "${layers[@]:1}"; do
    args+=("$out/cornell.exr" --ch "R=$layer.R,G=$layer.G,B=$layer.B" --add)
done
args+=("$out/cornell.exr" --ch R,G,B --fail 1e-4 --diff)
oiiotool "${args[@]}"
oiiotool "$out/cornell.exr" --ch R,G,B --colorconvert linear sRGB -d uint8 -o "$out/cornell.png"
echo "wrote $out/cornell.exr (layers: ${layers[*]}) and $out/cornell.png"
