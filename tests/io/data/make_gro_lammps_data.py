#!/usr/bin/env python3
"""Writes GROMACS .gro and LAMMPS data samples with other programs (committed).

  water_ase.gro        ASE (format "gromacs"): the ASE water molecule in a box
  traj.gro             MDAnalysis GROWriter, 3 frames: frame k is the water moved by
                       (0.5 k, 0, 0) angstrom (as in make_trajectories.py)
  si8_ase.data         ASE lammps-data, atom_style atomic, masses with "# Si" labels
  water_full_ase.data  ASE lammps-data, atom_style full (charges -0.8 and 0.4)
test_io_gro_data.c checks the positions (angstrom) and elements printed below.
Needs: pip install ase MDAnalysis numpy
"""
import os
import numpy as np
from ase.build import bulk, molecule
from ase.io import write
import MDAnalysis as mda

here = os.path.dirname(os.path.abspath(__file__))
out = lambda name: os.path.join(here, name)

w = molecule("H2O")
w.set_cell([10, 10, 10])
write(out("water_ase.gro"), w, format="gromacs")

u = mda.Universe.empty(3, n_residues=1, atom_resindex=[0, 0, 0], trajectory=True)
u.add_TopologyAttr("names", ["OW", "HW1", "HW2"])
u.add_TopologyAttr("resnames", ["SOL"])
u.add_TopologyAttr("resids", [1])
u.dimensions = [10, 10, 10, 90, 90, 90]
# GROWriter writes one frame per file; a .gro trajectory is frames one after another.
with open(out("traj.gro"), "w") as traj:
    for k in range(3):
        u.atoms.positions = w.positions + [0.5 * k, 0, 0]
        u.atoms.write(out("frame.gro"))
        traj.write(open(out("frame.gro")).read())
os.remove(out("frame.gro"))

si = bulk("Si", "diamond", a=5.43, cubic=True)
write(out("si8_ase.data"), si, format="lammps-data", atom_style="atomic", masses=True)
w.set_initial_charges([-0.8, 0.4, 0.4])
write(out("water_full_ase.data"), w, format="lammps-data", atom_style="full", masses=True)
print("water:", w.positions.tolist())
print("si8:", si.positions.tolist())
