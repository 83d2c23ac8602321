#!/usr/bin/env python3
"""Writes charmm_adk.pdb and charmm_adk.elements (committed; run once).

The protein is adenylate kinase from MDAnalysisTests (adk.psf + adk_open.pdb,
written by CHARMM): one residue of every residue name it has, so every amino-acid
atom name occurs. The PDB is written CHARMM style, as CHARMM/NAMD write it: atom
names left-justified in columns 13-16, segment id in 73-76, no element columns
77-78. Appended by hand: a TIP3 water (OH2 H1 H2), CHARMM ions SOD and CLA, and
an RCSB-style calcium HETATM ("CA" in residue "CA").

The truth in charmm_adk.elements (one symbol per atom) does not come from the
names: for the protein it is the element whose standard atomic weight is closest
to the atom's mass in the PSF (CHARMM's force-field masses); for the appended
atoms it is written by hand. make_charmm_pdb.py also checks that MDAnalysis'
name-based guesser agrees and prints where it does not.
Needs: pip install MDAnalysis MDAnalysisTests
"""
import os
import MDAnalysis as mda
from MDAnalysisTests.datafiles import PSF, PDB_small

here = os.path.dirname(os.path.abspath(__file__))
u = mda.Universe(PSF, PDB_small)
weights = {"H": 1.008, "C": 12.011, "N": 14.007, "O": 15.999, "S": 32.06}

seen, atoms = set(), []
for res in u.residues:
    if res.resname in seen:
        continue
    seen.add(res.resname)
    for a in res.atoms:
        el = min(weights, key=lambda e: abs(weights[e] - a.mass))
        assert abs(weights[el] - a.mass) < 0.1, (a.name, a.mass)
        atoms.append(("ATOM", a.name, res.resname, res.resid, a.position, el))

extra = [("ATOM", "OH2", "TIP3", 901, (1.0, 2.0, 3.0), "O"),
         ("ATOM", "H1", "TIP3", 901, (1.9, 2.0, 3.0), "H"),
         ("ATOM", "H2", "TIP3", 901, (0.8, 2.9, 3.0), "H"),
         ("ATOM", "SOD", "SOD", 902, (5.0, 5.0, 5.0), "Na"),
         ("ATOM", "CLA", "CLA", 903, (-5.0, 5.0, 5.0), "Cl"),
         ("HETATM", "CA", "CA", 904, (0.0, -5.0, 5.0), "Ca")]
atoms += extra

with open(os.path.join(here, "charmm_adk.pdb"), "w") as f, \
        open(os.path.join(here, "charmm_adk.elements"), "w") as t:
    f.write("REMARK written by make_charmm_pdb.py from MDAnalysisTests adk (CHARMM)\n")
    for i, (rec, name, resn, resid, p, el) in enumerate(atoms, 1):
        f.write("%-6s%5d %-4s %-4s %4d    %8.3f%8.3f%8.3f%6.2f%6.2f      %-4s\n"
                % (rec, i, name, resn, resid, p[0], p[1], p[2], 1.0, 0.0, "ADK"))
        t.write(el + "\n")
    f.write("END\n")

try:
    from MDAnalysis.guesser.default_guesser import DefaultGuesser
    g = DefaultGuesser(None)
    bad = [(n, r, e, g.guess_atom_element(n)) for _, n, r, _, _, e in atoms
           if g.guess_atom_element(n).capitalize() != e]
    print("%d atoms; MDAnalysis' guesser disagrees with the masses on %d: %s"
          % (len(atoms), len(bad), bad[:10]))
except ImportError:
    pass
