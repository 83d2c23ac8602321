#!/usr/bin/env python3
"""Writes the periodic cells, wrapped positions and images that ASE and MDAnalysis
read from the same files, for tests/io/test_io_periodic.c (run by CTest at test
time). Usage: dump_cells.py OUT. The files are MDAnalysisTests', this folder's, and
a few ASE writes next to OUT (triclinic cells with atoms outside them, in extended
XYZ, PDB and GRO). Exits 77 (CTest: skipped) without ASE or MDAnalysis.

OUT lines (paths absolute, FORMAT as rbf_format_name spells it):
  cell PATH FORMAT BY ax ay az bx by bz cx cy cz ox oy oz   (o: "-" = not checked)
  nocell PATH FORMAT BY
  wrap PATH FORMAT N, then N lines "x y z": ASE's atoms.wrap() of the file's atoms
      (a scaled LAMMPS dump: ASE's positions are relative to the box corner, its
      celldisp, which is added back: LAMMPS' own coordinates, as ours)
  repeat PATH FORMAT NA NB NC M, then M lines: ASE's atoms.repeat((NA, NB, NC))
BY says who read the truth: ase or mdanalysis (cells as
MDAnalysis.lib.mdamath.triclinic_vectors(u.dimensions)).
"""
import os, sys, warnings

warnings.simplefilter("ignore")
try:
    import numpy as np
    import ase
    import ase.io
    from ase.geometry import wrap_positions
    import MDAnalysis as mda
    from MDAnalysis.lib.mdamath import triclinic_vectors
    import MDAnalysisTests
except ImportError:
    print("ASE, MDAnalysis and MDAnalysisTests are needed: skipped")
    sys.exit(77)

HERE = os.path.dirname(os.path.abspath(__file__))
MDA = os.path.join(os.path.dirname(MDAnalysisTests.__file__), "data")
OUTDIR = os.path.dirname(os.path.abspath(sys.argv[1]))


def row(v):
    return " ".join("%.9g" % x for x in np.asarray(v, dtype=float).ravel())


def ase_read(path, fmt):
    # order=False: the file's order, as ours (ASE sorts a dump by id by default)
    kw = {"lammps-dump-text": {"index": 0, "order": False}, "lammps-data": {"atom_style": "atomic"}}
    return ase.io.read(path, format=fmt, **kw.get(fmt, {}))


def ase_cell(out, path, ours, fmt, origin=True):
    a = ase_read(path, fmt)
    if a.cell.rank == 0:
        out.write("nocell %s %s ase\n" % (path, ours))
    else:
        o = row(a.get_celldisp()) if origin else "- - -"
        out.write("cell %s %s ase %s %s\n" % (path, ours, row(a.cell[:]), o))


def mda_cell(out, path, ours):
    u = mda.Universe(path)
    d = u.dimensions
    if d is None:
        out.write("nocell %s %s mdanalysis\n" % (path, ours))
    else:
        out.write("cell %s %s mdanalysis %s 0 0 0\n" % (path, ours, row(triclinic_vectors(d))))


def positions(out, head, p):
    out.write("%s %d\n" % (head, len(p)))
    for x in p:
        out.write(row(x) + "\n")


def wrap_and_repeat(out, path, ours, fmt, reps):
    a = ase_read(path, fmt)
    # A scaled LAMMPS dump's positions are, in ASE (and MDAnalysis), relative to
    # the box corner, which ASE keeps as celldisp; ours are LAMMPS' own, from
    # x = xlo + xs lx + ...: the corner is added back to ASE's wrapped and
    # repeated positions (0 for the other formats).
    disp = a.get_celldisp().ravel() if fmt == "lammps-dump-text" else np.zeros(3)
    w = wrap_positions(a.positions, a.cell, pbc=True) + disp
    positions(out, "wrap %s %s" % (path, ours), w)
    r = a.repeat(reps)
    positions(out, "repeat %s %s %d %d %d" % ((path, ours) + tuple(reps)), r.positions + disp)


def ase_written():
    """Triclinic cells with atoms up to 1.5 cells outside, as ASE writes them."""
    rng = np.random.default_rng(7)
    cell = ase.geometry.cellpar_to_cell([9.0, 10.0, 11.0, 70.0, 80.0, 100.0])
    frac = rng.uniform(-1.5, 2.5, size=(40, 3))
    atoms = ase.Atoms(symbols=["O", "H", "C", "N"] * 10, positions=frac @ cell, cell=cell,
                      pbc=True)
    files = []
    for name, fmt in (("cells_ase.extxyz", "extxyz"), ("cells_ase.pdb", "proteindatabank"),
                      ("cells_ase.gro", "gromacs")):
        p = os.path.join(OUTDIR, name)
        ase.io.write(p, atoms, format=fmt)
        files.append((p, fmt))
    return files


with open(sys.argv[1], "w") as out:
    out.write("# written by dump_cells.py with ASE %s and MDAnalysis %s\n"
              % (ase.__version__, mda.__version__))
    written = ase_written()
    ours = {"extxyz": "xyz", "proteindatabank": "pdb", "gromacs": "gro"}
    for p, fmt in written:
        ase_cell(out, p, ours[fmt], fmt)
    mda_cell(out, os.path.join(MDA, "adk_oplsaa.pdb"), "pdb")   # CRYST1 60 60 90
    mda_cell(out, os.path.join(MDA, "4E43.pdb"), "pdb")
    mda_cell(out, os.path.join(MDA, "adk_oplsaa.gro"), "gro")   # a 9-number box
    mda_cell(out, os.path.join(HERE, "tempfactors_mda.pdb"), "pdb")  # CRYST1 1 1 1: none
    ase_cell(out, os.path.join(HERE, "water_ase.gro"), "gro", "gromacs")  # empty box line
    ase_cell(out, os.path.join(HERE, "si8.extxyz"), "xyz", "extxyz")
    ase_cell(out, os.path.join(HERE, "si8.xyz"), "xyz", "extxyz")  # plain XYZ: none
    ase_cell(out, os.path.join(HERE, "si8.lammpstrj"), "lammps", "lammps-dump-text")
    dump = os.path.join(MDA, "lammps", "albite_triclinic.dump")
    ase_cell(out, dump, "lammps", "lammps-dump-text")
    # ASE moves a data file's atoms to a corner at 0 (its celldisp is 0): the
    # edge vectors are checked, the corner is the file's xlo ylo zlo
    ase_cell(out, os.path.join(MDA, "lammps", "albite_triclinic.data"), "lammps-data",
             "lammps-data", origin=False)
    ase_cell(out, os.path.join(HERE, "si8_ase.data"), "lammps-data", "lammps-data",
             origin=False)
    wrap_and_repeat(out, written[0][0], "xyz", "extxyz", (2, 2, 1))
    wrap_and_repeat(out, written[1][0], "pdb", "proteindatabank", (1, 2, 3))
    wrap_and_repeat(out, written[2][0], "gro", "gromacs", (2, 1, 2))
    wrap_and_repeat(out, dump, "lammps", "lammps-dump-text", (2, 1, 3))
