#!/usr/bin/env python3
"""Writes the selection samples (committed) and selections.truth, the atoms
MDAnalysis' u.select_atoms() picks in them, for tests/io/test_io_select.c.

The samples are excerpts of MDAnalysisTests files, their atom lines copied verbatim:
  select_adk.pdb.gz   adk_open.pdb (CHARMM-written adenylate kinase, segment 4AKE,
                      no chains): residues 1-45
  select_4e43.pdb.gz  4E43.pdb (RCSB HIV protease: chains A B C, element columns,
                      alternate locations, waters and ligands): the ATOM records of
                      residues 1-20 and every HETATM record
  select_tip4p.gro.gz adk_oplsaa.gro (OPLS-AA adenylate kinase in TIP4P water, with
                      the virtual site MW, and NA+ ions): residues 1-30, the first
                      150 waters and every ion, the atom count rewritten

selections.truth, per selection:
  file NAME atoms N
  select OURS                 (docs/selections.md)
  mdanalysis THEIRS           (the same atoms in MDAnalysis' language)
  indices a-b c ...           (0-based atom indices, runs a-b inclusive; "none")
rbfvol skips PDB alternate locations other than blank, A and 1, so their atoms are
left out of MDAnalysis' answer (rbfvol's index still counts them).
Needs: pip install MDAnalysis MDAnalysisTests (2.9 or later, for 'water')
"""
import gzip, os, warnings
import MDAnalysis as mda
import MDAnalysisTests.datafiles as D

warnings.simplefilter("ignore")
here = os.path.dirname(os.path.abspath(__file__))


def box(x0, x1, y0, y1, z0, z1):
    return ("box %g %g %g %g %g %g" % (x0, x1, y0, y1, z0, z1),
            "prop x >= %g and prop x <= %g and prop y >= %g and prop y <= %g and "
            "prop z >= %g and prop z <= %g" % (x0, x1, y0, y1, z0, z1))


def sphere(x, y, z, r):
    return "sphere %g %g %g %g" % (x, y, z, r), "point %g %g %g %g" % (x, y, z, r)


def pdb_excerpt(src, keep):
    lines = open(src).read().splitlines()
    return [l for l in lines if not l.startswith(("ATOM", "HETATM")) or keep(l)]


def gro_excerpt(src):
    lines = open(src).read().splitlines()
    atoms = lines[2:-1]
    waters = [l for l in atoms if l[5:10].strip() == "SOL"]
    first_sol = {l[0:5] for l in waters[:4 * 150]}
    kept = [l for l in atoms if int(l[0:5]) <= 30 or l[0:5] in first_sol
            or l[5:10].strip() == "NA+"]
    return [lines[0], "%5d" % len(kept)] + kept + [lines[-1]]


samples = [
    ("select_adk.pdb.gz",
     pdb_excerpt(D.PDB_small, lambda l: int(l[22:26]) <= 45),
     [("protein", "protein"), ("name CA", "name CA"),
      ("resname LYS ARG and not name H*", "resname LYS ARG and not name H*"),
      ("resid 5:12 or resid 30-33", "resid 5:12 or resid 30-33"),
      ("resid 1 to 4", "resid 1 to 4"),
      ("index 10:20 or index 100", "index 10:20 or index 100"),
      ("segid 4AKE and name N C", "segid 4AKE and name N C"),
      ("not (name C* or name N*)", "not (name C* or name N*)"),
      ("name ?G*", "name ?G*"),
      sphere(-5, 10, 5, 9), box(-10, 5, 0, 20, -5, 15)]),
    ("select_4e43.pdb.gz",
     pdb_excerpt(D.PDB_full, lambda l: l.startswith("HETATM") or int(l[22:26]) <= 20),
     [("chain B", "chainID B"), ("water", "water"), ("element S", "element S"),
      ("chain A and resid 3:9 and not element C", "chainID A and resid 3:9 and not element C"),
      ("resname DMS ACT GOL BME", "resname DMS ACT GOL BME"), ("segid C", "segid C"),
      ("not protein and not water", "not protein and not water"),
      ("(chain A or chain C) and (name CA or element O) and not water",
       "(chainID A or chainID C) and (name CA or element O) and not water")]),
    ("select_tip4p.gro.gz", gro_excerpt(D.GRO),
     [("water", "water"), ("ions", "resname NA+"), ("name MW", "name MW"),
      ("protein and name H*", "protein and name H*"),
      ("resid 2:5 or resname SOL and name OW", "resid 2:5 or resname SOL and name OW"),
      ("not water and not protein", "not water and not protein"),
      box(20, 40, 20, 40, 20, 40), sphere(40, 40, 30, 10)]),
]


def runs(ix):
    out, i = [], 0
    while i < len(ix):
        j = i
        while j + 1 < len(ix) and ix[j + 1] == ix[j] + 1:
            j += 1
        out.append(str(ix[i]) if i == j else "%d-%d" % (ix[i], ix[j]))
        i = j + 1
    return " ".join(out) if out else "none"


with open(os.path.join(here, "selections.truth"), "w") as t:
    t.write("# written by make_selections.py with MDAnalysis %s\n" % mda.__version__)
    for name, lines, selections in samples:
        plain = os.path.join(here, name[:-3])
        with open(plain, "w") as f:
            f.write("\n".join(lines) + "\n")
        u = mda.Universe(plain)
        keep = None
        if hasattr(u.atoms, "altLocs"):
            keep = {a.index for a in u.atoms if a.altLoc in ("", "A", "1")}
        t.write("file %s atoms %d\n" % (name, len(u.atoms)))
        for ours, theirs in selections:
            ix = [i for i in u.select_atoms(theirs).indices if keep is None or i in keep]
            assert ix, (name, theirs)
            t.write("select %s\nmdanalysis %s\nindices %s\n" % (ours, theirs, runs(ix)))
            print("%-20s %-60s %5d atoms" % (name, ours, len(ix)))
        with open(plain, "rb") as f, gzip.GzipFile(os.path.join(here, name), "wb",
                                                   mtime=0) as g:
            g.write(f.read())
        os.remove(plain)
