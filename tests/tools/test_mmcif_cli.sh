#!/bin/sh
# rbfrender on PDBx/mmCIF files: MDAnalysisTests' 1BD2.cif.gz renders byte-identically
# to its PDB twin 1BD2.pdb.gz (same atoms, elements, B-factors), plain, with a
# selection and coloured by B-factor; a multi-model file's models are frames; a
# missing item is named. Skipped (77) without MDAnalysisTests.
# usage: test_mmcif_cli.sh RBFRENDER WORKDIR
set -u
R="$1"; D="$2"
. "$(dirname "$0")/cli_lib.sh"
M=$(python3 -c "import MDAnalysisTests,os;print(os.path.dirname(MDAnalysisTests.__file__))" \
    2>/dev/null) || { echo "MDAnalysisTests not installed: skipped"; exit 77; }
M="$M/data/mmcif"
TINY="--width 48 --height 48 --threads 2"

same() { # name options...: the mmCIF and the PDB render alike
  what="$1"; shift
  expect_rc 0 "$what: mmcif" "$R" --file "$M/1BD2.cif.gz" "$@" $TINY -o "$D/cif.png"
  expect_rc 0 "$what: pdb" "$R" --file "$M/1BD2.pdb.gz" "$@" $TINY -o "$D/pdb.png"
  cmp -s "$D/cif.png" "$D/pdb.png" && pass "$what: the images are identical" \
    || fail "$what: the mmCIF image differs from the PDB's"
}
same "plain"
same "alpha carbons by B-factor" --select "protein and name CA" --color-by bfactor
same "elements as fields" --field-mode element --select "chain A and not element C"
# (one field: the second model has an element the first has not)
expect_rc 0 "models as frames" "$R" --file "$M/multimodel_warning.cif.gz" --all-frames \
  --field-mode one $TINY -o "$D/m.png"
has "frames 0-1 of 2" "two models, two frames"
expect_rc 2 "a missing item" "$R" --file "$M/1BD2.cif.gz" --color-by nope $TINY -o "$D/x.png"
has "'nope'" "the message names the item"

if [ "$fails" -eq 0 ]; then echo "mmcif cli: all passed"; exit 0; fi
echo "mmcif cli: $fails failed"
exit 1
