#!/usr/bin/env python3
"""Writes what MDAnalysis reads from MDAnalysisTests' topology + trajectory pairs, for
tests/io/test_io_topology.c (run by CTest at test time: the files are MDAnalysisTests',
not committed). Usage: dump_mda_topology.py OUT. Exits 77 (CTest: skipped) without
MDAnalysis and MDAnalysisTests.

OUT, per pair:
  case TOPOLOGY TRAJECTORY atoms N frames F          (absolute paths)
  atom NAME RESNAME RESID SEGID ELEMENT TYPE CHARGE MASS   (N lines; "-" for empty)
  select COUNT TEXT    (atoms MDAnalysis' select_atoms(TEXT) picks; the same text in
                        docs/selections.md's language)
  frame K cell A B C alpha beta gamma   (or: frame K nocell), then N lines "x y z"
  end
The NetCDF trajectory of bala.prmtop is also written as OUT's directory/bala.dcd with
MDAnalysis (pair "bala.prmtop bala.dcd"), so that PRMTOP is checked with a DCD too.
A PRMTOP has no segments: MDAnalysis' placeholder segid SYSTEM is written as "-".
Elements: the topology's own (PRMTOP ATOMIC_NUMBER) where MDAnalysis reads them,
else MDAnalysis' guess from the names (its default guesser).
"""
import os, sys, warnings

warnings.simplefilter("ignore")

warnings.simplefilter("ignore")
try:
    import MDAnalysis as mda
    import MDAnalysisTests
except ImportError:
    print("MDAnalysis and MDAnalysisTests are needed: skipped")
    sys.exit(77)

D = os.path.join(os.path.dirname(MDAnalysisTests.__file__), "data")
PAIRS = [("adk.psf", "adk_dims.dcd"), ("Amber/bala.prmtop", "Amber/bala.ncdf"),
         ("Amber/ace_tip3p.parm7", "Amber/ace_tip3p.nc")]
SELECT = ["protein", "name CA", "resname ALA GLY", "segid 4AKE", "resid 5-9",
          "protein and not name H*", "water", "resname WAT and name O"]
outdir = os.path.dirname(os.path.abspath(sys.argv[1]))
bala_dcd = os.path.join(outdir, "bala.dcd")
u = mda.Universe(os.path.join(D, "Amber/bala.prmtop"), os.path.join(D, "Amber/bala.ncdf"))
with mda.Writer(bala_dcd, n_atoms=len(u.atoms)) as w:
    for ts in u.trajectory:
        w.write(u.atoms)
PAIRS.append(("Amber/bala.prmtop", bala_dcd))


def word(s):
    s = str(s).strip()
    return s.replace(" ", "_") if s else "-"


with open(sys.argv[1], "w") as out:
    out.write("# written by dump_mda_topology.py with MDAnalysis %s\n" % mda.__version__)
    for top, traj in PAIRS:
        u = mda.Universe(os.path.join(D, top), os.path.join(D, traj))
        a = u.atoms
        if not hasattr(a, "elements"):
            u.guess_TopologyAttrs(to_guess=["elements"])
        n, nf = len(a), len(u.trajectory)
        out.write("case %s %s atoms %d frames %d\n" % (os.path.join(D, top),
                                                      os.path.join(D, traj), n, nf))
        prmtop = top.endswith((".prmtop", ".parm7"))
        for i in range(n):
            out.write("atom %s %s %d %s %s %s %.6f %.5f\n" % (
                word(a.names[i]), word(a.resnames[i]), a.resids[i], "-" if prmtop and a.segids[i] == "SYSTEM" else word(a.segids[i]),
                word(a.elements[i]).capitalize(), word(a.types[i]), a.charges[i],
                a.masses[i]))
        for text in SELECT:
            out.write("select %d %s\n" % (len(u.select_atoms(text)), text))
        for k in sorted({0, nf // 2, nf - 1}):
            ts = u.trajectory[k]
            if ts.dimensions is None:
                out.write("frame %d nocell\n" % k)
            else:
                out.write("frame %d cell %s\n" % (k, " ".join("%.6f" % v for v in ts.dimensions)))
            for p in ts.positions:
                out.write("%.5f %.5f %.5f\n" % tuple(p))
        out.write("end\n")
