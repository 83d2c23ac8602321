#!/usr/bin/env python3
"""Writes samples whose per-atom columns other programs wrote or read (committed),
and attributes.truth: the values those programs give, one line per (file, column):
    FILE COLUMN v0 v1 ...
test_io_attribute.c reads each FILE with attribute_column = COLUMN and compares.

  mass_q_elem.lammpstrj  MDAnalysisTests' LAMMPS dump (id mol type x y z element q
                         proc mass); truth: MDAnalysis DumpReader additional_columns
  velocity.gro           MDAnalysisTests' sample_velocity_file.gro; truth: MDAnalysis
                         velocities (A/ps) / 10, as the file stores nm/ps
  charges_ase.extxyz     ASE: ethanol with initial charges and momenta
  tempfactors_mda.pdb    MDAnalysis PDBWriter: tempfactors, occupancies, formal charges
  attr_snap.hdf5         h5py: a GADGET-like PartType0 with Velocities (N, 3) and
                         InternalEnergy
  water_full_ase.data    (make_gro_lammps_data.py) ASE lammps-data, charges q
  fields16_i4.npy, fields16_u1.npy  NumPy: field ids (k % 3, as int32 and uint8)
                         beside points16.npy (make_samples.py); truth "fields"
Needs: pip install ase MDAnalysis MDAnalysisTests h5py numpy
"""
import os, shutil
import numpy as np
import MDAnalysis as mda
from MDAnalysisTests import datafiles
from ase.build import molecule
from ase.io import write

here = os.path.dirname(os.path.abspath(__file__))
out = lambda name: os.path.join(here, name)
data = os.path.dirname(datafiles.__file__) + "/data"
truth = []

def record(name, column, values):
    truth.append("%s %s %s" % (name, column, " ".join("%.9g" % v for v in values)))

shutil.copy(data + "/lammps/mass_q_elem.lammpstrj", out("mass_q_elem.lammpstrj"))
u = mda.Universe(out("mass_q_elem.lammpstrj"), format="LAMMPSDUMP",
                 additional_columns=["q", "mass"])
# MDAnalysis sorts atoms by id; the file (and rbfvol_io) keeps the rows' order.
rows = [l.split() for l in open(out("mass_q_elem.lammpstrj")).read().split("ITEM: ATOMS")[1]
        .splitlines()[1:31]]
order = [list(u.atoms.ids).index(int(r[0])) for r in rows]
record("mass_q_elem.lammpstrj", "q", u.trajectory.ts.data["q"][order])
record("mass_q_elem.lammpstrj", "mass", u.trajectory.ts.data["mass"][order])

shutil.copy(data + "/sample_velocity_file.gro", out("velocity.gro"))
u = mda.Universe(out("velocity.gro"))
for k, c in enumerate("xyz"):
    record("velocity.gro", "v" + c, u.atoms.velocities[:, k] / 10.0)

m = molecule("CH3CH2OH")
q = np.linspace(-0.6, 0.3, len(m))
m.set_initial_charges(q)
m.set_momenta(np.arange(3 * len(m), dtype=float).reshape(-1, 3) * 0.25 - 2.0)
write(out("charges_ase.extxyz"), m, format="extxyz")
record("charges_ase.extxyz", "initial_charges", m.get_initial_charges())
record("charges_ase.extxyz", "momenta[1]", m.get_momenta()[:, 1])

u = mda.Universe.empty(4, n_residues=1, atom_resindex=[0] * 4, trajectory=True)
u.add_TopologyAttr("names", ["N", "CA", "C", "O"])
u.add_TopologyAttr("resnames", ["GLY"])
u.add_TopologyAttr("resids", [1])
u.add_TopologyAttr("elements", ["N", "C", "C", "O"])
u.add_TopologyAttr("tempfactors", [10.5, 20.25, 30.0, 45.75])
u.add_TopologyAttr("occupancies", [1.0, 0.5, 0.75, 0.25])
u.add_TopologyAttr("formalcharges", [1, 0, 0, -1])
u.atoms.positions = [[0, 0, 0], [1.45, 0, 0], [2.0, 1.4, 0], [3.2, 1.6, 0]]
u.atoms.write(out("tempfactors_mda.pdb"))
r = mda.Universe(out("tempfactors_mda.pdb"))
record("tempfactors_mda.pdb", "bfactor", r.atoms.tempfactors)
record("tempfactors_mda.pdb", "occupancy", r.atoms.occupancies)
record("tempfactors_mda.pdb", "charge", r.atoms.formalcharges)

import h5py
rng = np.random.default_rng(7)
n = 12
with h5py.File(out("attr_snap.hdf5"), "w") as f:
    g = f.create_group("PartType0")
    g["Coordinates"] = rng.uniform(0, 10, (n, 3))
    g["SmoothingLength"] = np.full(n, 1.5)
    g["Velocities"] = rng.normal(0, 100, (n, 3)).astype(np.float32)
    g["InternalEnergy"] = rng.uniform(1, 5, n).astype(np.float32)
with h5py.File(out("attr_snap.hdf5"), "r") as f:
    record("attr_snap.hdf5", "InternalEnergy", f["PartType0/InternalEnergy"][:])
    record("attr_snap.hdf5", "Velocities[2]", f["PartType0/Velocities"][:, 2])

from ase.io import read
w = read(out("water_full_ase.data"), format="lammps-data", style="full")
record("water_full_ase.data", "q", w.get_initial_charges())

ids = np.arange(16) % 3
np.save(out("fields16_i4.npy"), ids.astype("<i4"))
np.save(out("fields16_u1.npy"), ids.astype("u1"))
record("fields16_i4.npy", "fields", ids)

open(out("attributes.truth"), "w").write("\n".join(truth) + "\n")
print("\n".join(truth))
