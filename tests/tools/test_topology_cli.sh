#!/bin/sh
# --topology: a PSF or PRMTOP names the atoms of a DCD (MDAnalysisTests' adenylate
# kinase, 3341 atoms, and alanine dipeptide in water, 2661), so that elements, fields
# and selections work on its frames; a saved scene keeps it (read.topology) and
# replays the same atoms; a topology of another atom count is an error naming both
# files (exit 2, options that do not fit). Skipped (77) without MDAnalysisTests. usage: test_topology_cli.sh RBFRENDER WORKDIR
set -u
R="$1"; D="$2"
. "$(dirname "$0")/cli_lib.sh"
M=$(python3 -c "import MDAnalysisTests,os;print(os.path.dirname(MDAnalysisTests.__file__))" \
    2>/dev/null) || { echo "MDAnalysisTests not installed: skipped"; exit 77; }
M="$M/data"
TINY="--width 32 --height 32 --threads 2"

expect_rc 0 "psf + dcd, alpha carbons" "$R" --topology "$M/adk.psf" --file "$M/adk_dims.dcd" \
  --select "protein and name CA" --field-mode element $TINY -o "$D/ca.png" \
  --save-scene "$D/ca.json"
has "particles   214" "214 alpha carbons (MDAnalysis: 214)"
grep -q '"topology"' "$D/ca.json" && pass "the saved scene names the topology" \
  || fail "the saved scene names the topology"
expect_rc 0 "replay the saved scene" "$R" --scene-file "$D/ca.json" -o "$D/ca2.png"
has "particles   214" "the replay reads the same 214 atoms"
expect_rc 0 "psf + dcd, elements" "$R" --topology "$M/adk.psf" --file "$M/adk_dims.dcd" \
  --field-mode element --frame 97 $TINY -o "$D/e.png"
has "fields 5" "5 elements (H C N O S)"
expect_rc 2 "a topology of other atoms" "$R" --topology "$M/Amber/bala.prmtop" \
  --file "$M/adk_dims.dcd" $TINY -o "$D/x.png"
has "bala.prmtop has 2661 atoms, the frame of adk_dims.dcd has 3341" "names both files and counts"
expect_rc 1 "a psf as --file" "$R" --file "$M/adk.psf" $TINY -o "$D/x.png"
has "give it as the topology option (--topology" "says how a topology is read"

if [ "$fails" -eq 0 ]; then echo "topology cli: all passed"; exit 0; fi
echo "topology cli: $fails failed"
exit 1
