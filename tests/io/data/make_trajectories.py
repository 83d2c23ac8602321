#!/usr/bin/env python3
"""Writes the trajectory and compressed samples under tests/io/data (committed).

Frame k of every trajectory is the ASE water molecule moved by (0.5 k, 0, 0):
test_io_trajectory.c checks each frame against that rule, not against the reader.
  traj.extxyz       4 frames, ASE (extxyz)
  traj.pdb          4 MODELs, ASE (proteindatabank)
  traj.lammpstrj    4 timesteps, written here (LAMMPS "dump custom" layout)
  snap_000..002.h5  a numbered series, h5py (/PartType0/Coordinates)
  *.gz / *.bz2      the gzip and bzip2 tools' output for traj.* and si8.xyz
Needs: pip install ase h5py numpy; the gzip and bzip2 programs.
"""
import os, subprocess
import numpy as np
import h5py
from ase.build import molecule
from ase.io import write

here = os.path.dirname(os.path.abspath(__file__))
out = lambda name: os.path.join(here, name)
frames = []
for k in range(4):
    w = molecule("H2O")
    w.translate([0.5 * k, 0.0, 0.0])
    frames.append(w)
write(out("traj.extxyz"), frames, format="extxyz")
write(out("traj.pdb"), frames, format="proteindatabank")
with open(out("traj.lammpstrj"), "w") as f:
    for k, w in enumerate(frames):
        f.write("ITEM: TIMESTEP\n%d\nITEM: NUMBER OF ATOMS\n3\n" % (100 * k))
        f.write("ITEM: BOX BOUNDS pp pp pp\n-5 5\n-5 5\n-5 5\nITEM: ATOMS id element x y z\n")
        for i, (s, p) in enumerate(zip(w.get_chemical_symbols(), w.positions)):
            f.write("%d %s %.6f %.6f %.6f\n" % (i + 1, s, *p))
for k in range(3):
    with h5py.File(out("snap_%03d.h5" % k), "w") as h:
        h.create_group("Header")
        h["PartType0/Coordinates"] = frames[k].positions.astype("<f4")
for name in ("traj.extxyz", "traj.pdb", "traj.lammpstrj", "si8.xyz"):
    subprocess.run("gzip -9 -n -c %s > %s.gz" % (name, name), shell=True, cwd=here, check=True)
    subprocess.run("bzip2 -9 -c %s > %s.bz2" % (name, name), shell=True, cwd=here, check=True)
print("water positions (frame 0):", frames[0].positions.tolist())
