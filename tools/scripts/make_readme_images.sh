#!/usr/bin/env bash
# Renders the README's images (docs/images/*.png) with build/tools/rbfrender:
# real molecules from MDAnalysisTests' data files (written by others, not by
# this project) with no options but the size, then feature images from the
# built-in scenes: density, shading, colour by attribute, a field subset,
# opaque spheres. Usage: bash tools/scripts/make_readme_images.sh [BUILD_DIR] (default build).
# The molecules need python3 with MDAnalysisTests (python/setup_python.sh installs it).
set -euo pipefail
cd "$(dirname "$0")/../.."
render="${1:-build}/tools/rbfrender"
out=docs/images
mkdir -p "$out"
size=(--width 256 --height 256 --frames 1 --quiet)
mda=$(python3 -c 'import os, MDAnalysisTests.datafiles as d; print(os.path.dirname(d.PDB_small))')
# adenylate kinase (3341 atoms): the first picture, and the view down z; small
# molecules (water, methane, acetic acid, ammonia: 19 atoms)
"$render" --file "$mda/adk_open.pdb" --width 384 --height 384 --quiet -o "$out/adk_default.png"
"$render" --file "$mda/adk_open.pdb" --view z --width 384 --height 384 --quiet -o "$out/adk_view_z.png"
"$render" --file "$mda/water_methane_acetic-acid_ammonia.pdb" --width 384 --height 384 --quiet \
  -o "$out/small_molecules_default.png"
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
