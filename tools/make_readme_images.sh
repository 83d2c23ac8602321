#!/usr/bin/env bash
# Renders the README's feature images (docs/images/*.png) from built-in scenes
# with build/tools/rbfrender: density, shading, colour by attribute, a field
# subset, opaque spheres. Usage: bash tools/make_readme_images.sh [BUILD_DIR] (default build).
set -euo pipefail
cd "$(dirname "$0")/.."
render="${1:-build}/tools/rbfrender"
out=docs/images
mkdir -p "$out"
size=(--width 256 --height 256 --frames 1 --quiet)
nano=(--scene nanosphere --n 20000 --seed 1)
cloud=(--scene clustered --n 100000 --seed 1)
"$render" "${nano[@]}" "${size[@]}" -o "$out/density.png"
"$render" "${nano[@]}" "${size[@]}" --light -o "$out/lit.png"
"$render" "${nano[@]}" "${size[@]}" --fields 1 --light -o "$out/field1_lit.png"
"$render" --scene nanosphere --n 2000 --seed 1 "${size[@]}" --light --spheres 0.6 --sphere-fields 1 \
  -o "$out/spheres_lit.png"
"$render" "${cloud[@]}" "${size[@]}" -o "$out/cloud_density.png"
"$render" "${cloud[@]}" "${size[@]}" --light --light-dir 1,1,1 -o "$out/cloud_lit.png"
"$render" "${cloud[@]}" "${size[@]}" --color-by x --color-map viridis -o "$out/cloud_color_by_x.png"
ls -l "$out"
