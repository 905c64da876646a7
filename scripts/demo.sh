#!/usr/bin/env bash
# The main job on the bundled example: install what is missing, build, and prove with the
# automata (no render needed) that a set of AOVs adds back up to the beauty.
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/setup.sh
cmake --preset release >/dev/null
cmake --build --preset release --target lpe-comp
comp=build/release/apps/lpe-comp/lpe-comp
example=examples/beauty_partition

echo
echo "== V-Ray's render-element expressions: disjoint, but do they cover the beauty?"
"$comp" check --aov-file "$example/vray_render_elements.txt" || true
echo
echo "== How V-Ray's GI expression reads, and the shortest paths it matches"
"$comp" explain 'C<RD>(.+L|.*[OB])'
echo
echo "== The example's AOV set ($example/aovs.txt): a partition of the beauty"
"$comp" check --aov-file "$example/aovs.txt"
