#!/usr/bin/env python3
"""Writes charmm_ifabp.data.gz (committed) and lammps_masses.truth, for
tests/io/test_io_lammps_masses.c: elements of a LAMMPS data file whose Masses rows
carry no labels, guessed from the masses.

charmm_ifabp.data.gz is an excerpt of MDAnalysisTests' ifabp_apo_100mM.data.bz2
(charmm2lammps: intestinal fatty-acid binding protein in water with NaCl, 32 atom
types, Masses 1.008 12.011 14.007 15.999 15.9994 32.06 22.98977 35.45, no labels):
its header (atom count rewritten, the bonded counts left out), the Masses section and
the Atoms rows of atoms 1-600, the first row of every type, every ion and 30 water
molecules, in the file's order; the sections after Atoms are left out.

The truth is MDAnalysis': the atoms and their types as its DATAParser reads them,
and per type the element whose mass in MDAnalysis' own table
(MDAnalysis.guesser.tables.masses) is within 0.015 u of the type's mass.
  atoms N
  type T mass M element E     (one per type; E "X" when no element matches)
  types t1 t2 ...             (every atom's type, in order)
Needs: pip install MDAnalysis MDAnalysisTests
"""
import bz2, gzip, os, warnings
import MDAnalysis as mda
from MDAnalysis.guesser.tables import masses as table
import MDAnalysisTests.datafiles as D

warnings.simplefilter("ignore")
here = os.path.dirname(os.path.abspath(__file__))
lines = bz2.open(D.LAMMPSdata2, "rt").read().splitlines()
atoms_at = next(i for i, l in enumerate(lines) if l.startswith("Atoms"))
end = next(i for i in range(atoms_at + 2, len(lines)) if not lines[i].strip())
rows = lines[atoms_at + 2:end]
seen, waters, keep = set(), 0, []
for r in rows:
    w = r.split()
    first = w[2] not in seen
    seen.add(w[2])
    if w[2] in ("4", "29"):  # water H and O: 30 molecules
        if w[2] == "29":
            waters += 1
        if waters > 30 and not first:
            continue
    if int(w[0]) <= 600 or first or w[2] in ("4", "29", "31", "32"):
        keep.append(r)
head = []
for l in lines[:atoms_at]:
    if any(k in l for k in ("bonds", "angles", "dihedrals", "impropers", "bond types",
                            "angle types", "dihedral types", "improper types")):
        continue
    if l.strip().endswith("atoms"):
        l = "%12d  atoms" % len(keep)
    head.append(l)
masses_at = next(i for i, l in enumerate(head) if l.strip() == "Masses")
masses_end = next(i for i in range(masses_at + 2, len(head)) if not head[i].strip())
text = "\n".join(head[:masses_end + 1] + ["Atoms", ""] + keep) + "\n"
plain = os.path.join(here, "charmm_ifabp.data")
with open(plain, "w") as f:
    f.write(text)
u = mda.Universe(plain, format="DATA")
with open(os.path.join(here, "lammps_masses.truth"), "w") as t:
    t.write("# written by make_lammps_masses.py with MDAnalysis %s\n" % mda.__version__)
    t.write("atoms %d\n" % len(u.atoms))
    for l in head[masses_at + 2:masses_end]:
        ty, m = l.split()[:2]
        near = sorted({e.capitalize() for e, w in table.items() if abs(w - float(m)) <= 0.015})
        el = near[0] if len(near) == 1 else "X"
        t.write("type %s mass %s element %s\n" % (ty, m, el))
        print("type %s mass %s -> %s" % (ty, m, near))
    t.write("types %s\n" % " ".join(u.atoms.types))
with open(plain, "rb") as f, gzip.GzipFile(plain + ".gz", "wb", mtime=0) as g:
    g.write(f.read())
os.remove(plain)
print(len(u.atoms), "atoms")
