#!/usr/bin/env python3
"""Writes what MDAnalysis reads from the PDB twins of MDAnalysisTests' mmCIF files, for
tests/io/test_io_mmcif.c (run by CTest at test time: the files are MDAnalysisTests',
not committed). Usage: dump_mda_mmcif.py OUT. Exits 77 (CTest: skipped) without
MDAnalysis and MDAnalysisTests.

OUT, per pair (the mmCIF file and MDAnalysis' read of its .pdb.gz twin):
  case CIF atoms N                    (absolute path; N atoms after alternate locations)
  atom NAME RESNAME RESID CHAIN ELEMENT BFACTOR OCCUPANCY X Y Z   (N lines; "-" empty)
  select COUNT TEXT                   (atoms MDAnalysis' select_atoms(TEXT) picks)
  end
and per multi-model file:
  models CIF COUNT0 COUNT1 ...        (_atom_site rows of each model, alternate
                                       locations other than A left out)
Alternate locations: rbfvol keeps blank, A and 1 (as its PDB reader does), MDAnalysis
keeps every one, so the others are left out here.
The row counts of a multi-model file come from a plain reading of its _atom_site loop
here (whitespace and quotes, shlex), not from MDAnalysis, which reads no mmCIF without gemmi.
"""
import gzip, os, shlex, sys, warnings

warnings.simplefilter("ignore")
try:
    import MDAnalysis as mda
    import MDAnalysisTests
except ImportError:
    print("MDAnalysis and MDAnalysisTests are needed: skipped")
    sys.exit(77)

D = os.path.join(os.path.dirname(MDAnalysisTests.__file__), "data", "mmcif")
PAIRS = ["1BD2_short", "1BD2", "3KPR", "3PWP"]
MULTI = ["multimodel_warning.cif.gz"]
SELECT = ["name CA", "resname ALA GLY", "resid 5-9", "chainID A", "protein and not name H*",
          "element O"]
KEEP_ALT = ("", "A", "1")


def word(s):
    s = str(s).strip()
    return s.replace(" ", "_") if s else "-"


def models(path):
    """Rows per model of the _atom_site loop (a loop_ of whitespace/quote tokens)."""
    tags, counts, order = [], {}, []
    with gzip.open(path, "rt") as f:
        lines = f.read().splitlines()
    i = 0
    while i < len(lines) and not lines[i].startswith("_atom_site."):
        i += 1
    while i < len(lines) and lines[i].startswith("_atom_site."):
        tags.append(lines[i].split()[0][len("_atom_site."):])
        i += 1
    m, alt = tags.index("pdbx_PDB_model_num"), tags.index("label_alt_id")
    for line in lines[i:]:
        if line.startswith(("#", "loop_", "_")):
            break
        v = shlex.split(line)
        if v[alt] not in (".", "A", "1"):
            continue
        if v[m] not in counts:
            counts[v[m]] = 0
            order.append(v[m])
        counts[v[m]] += 1
    return [counts[k] for k in order]


with open(sys.argv[1], "w") as out:
    out.write("# written by dump_mda_mmcif.py with MDAnalysis %s\n" % mda.__version__)
    for name in PAIRS:
        u = mda.Universe(os.path.join(D, name + ".pdb.gz"))
        a = u.atoms
        keep = [i for i in range(len(a)) if a.altLocs[i].strip() in KEEP_ALT]
        out.write("case %s atoms %d\n" % (os.path.join(D, name + ".cif.gz"), len(keep)))
        for i in keep:
            out.write("atom %s %s %d %s %s %.2f %.2f %.3f %.3f %.3f\n" % (
                word(a.names[i]), word(a.resnames[i]), a.resids[i], word(a.chainIDs[i]),
                word(a.elements[i]).capitalize(), a.tempfactors[i], a.occupancies[i],
                *a.positions[i]))
        for text in SELECT:
            s = u.select_atoms(text)
            out.write("select %d %s\n" % (sum(1 for x in s.altLocs if x.strip() in KEEP_ALT),
                                           text))
        out.write("end\n")
    for name in MULTI:
        path = os.path.join(D, name)
        out.write("models %s %s\n" % (path, " ".join(str(c) for c in models(path))))
