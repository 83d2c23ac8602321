#!/usr/bin/env python3
"""Writes the sample files under tests/io/data with well-known tools, once.

The outputs are committed so the tests need no Python. Needs the PyPI packages
ase, numpy and h5py (pip install ase numpy h5py). test_io_samples.c checks the
numbers printed in EXPECT below against what rbfvol_io reads.
"""
import os
import numpy as np
import h5py
from ase.build import bulk, molecule
from ase.io import write

here = os.path.dirname(os.path.abspath(__file__))
out = lambda name: os.path.join(here, name)

# quartz-like SiO2 is overkill; a small alpha-quartz cell from ase.build.bulk is
# not available, so use an 8-atom diamond Si cell plus a water molecule.
si = bulk("Si", "diamond", a=5.43, cubic=True)          # 8 atoms
water = molecule("H2O")                                  # 3 atoms
write(out("si8.xyz"), si, format="xyz")                  # plain XYZ (ASE writes extxyz-ish)
si.set_array("charge", np.linspace(-1, 1, len(si)))
write(out("si8.extxyz"), si, format="extxyz")            # Properties=species:S:1:pos:R:3:charge:R:1
water2 = water.copy()
water2.translate([1.0, 0.0, 0.0])
write(out("water.pdb"), [water, water2], format="proteindatabank")  # 2 models

# LAMMPS text dump, format documented in the LAMMPS manual ("dump" command): ASE
# reads but does not write it, so it is written by hand from the Si cell.
with open(out("si8.lammpstrj"), "w") as f:
    for step in (0, 100):
        f.write("ITEM: TIMESTEP\n%d\nITEM: NUMBER OF ATOMS\n%d\n" % (step, len(si)))
        f.write("ITEM: BOX BOUNDS pp pp pp\n")
        for k in range(3):
            f.write("0.0 %.6f\n" % si.cell[k][k])
        f.write("ITEM: ATOMS id type xs ys zs\n")
        s = si.get_scaled_positions()
        for i in range(len(si)):
            f.write("%d %d %.6f %.6f %.6f\n" % (i + 1, 1 + i % 2, *s[i]))

# numpy .npy: float64 positions and float32 values (np.save, format v1).
rng = np.random.default_rng(7)
pos = rng.uniform(-1, 1, size=(16, 3))
np.save(out("points16.npy"), pos)
np.save(out("values16.npy"), np.arange(16, dtype=np.float32))

# GADGET-style HDF5 snapshot (h5py): gas with smoothing lengths, DM with MassTable.
with h5py.File(out("snap_gadget.hdf5"), "w") as f:
    h = f.create_group("Header")
    h.attrs["NumPart_ThisFile"] = np.array([4, 2, 0, 0, 0, 0], dtype=np.uint32)
    h.attrs["MassTable"] = np.array([0, 0.5, 0, 0, 0, 0], dtype=np.float64)
    g = f.create_group("PartType0")
    g["Coordinates"] = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=np.float64)
    g["SmoothingLength"] = np.array([1, 2, 3, 4], dtype=np.float32)
    g["Masses"] = np.array([1, 1, 2, 2], dtype=np.float32)
    g["Density"] = np.array([0.1, 0.2, 0.3, 0.4], dtype=np.float32)
    d = f.create_group("PartType1")
    d["Coordinates"] = np.array([[5, 5, 5], [6, 6, 6]], dtype=np.float32)

EXPECT = {
    "si8 first atom": si.positions[0].tolist(), "si8 last atom": si.positions[-1].tolist(),
    "water O": water.positions[0].tolist(), "points16[0]": pos[0].tolist(),
}
for k, v in EXPECT.items():
    print(k, v)
