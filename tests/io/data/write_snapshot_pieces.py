#!/usr/bin/env python3
"""Writes multi-file GADGET/SWIFT-layout snapshots with h5py for
tests/io/test_io_hdf5_pieces.c and tests/tools/test_hdf5_pieces_cli.sh, and what h5py
reads back from them. Usage: write_snapshot_pieces.py OUTDIR. Exits 77 (CTest:
skipped) without h5py.

OUTDIR gets:
  snap_004.0.hdf5 snap_004.1.hdf5 snap_004.2.hdf5   one snapshot in 3 pieces (Header
      NumFilesPerSnapshot 3, NumPart_ThisFile per piece, NumPart_Total): gas (PartType0:
      Coordinates in double, SmoothingLength, Masses, Velocities) 5 + 3 + 4 particles,
      dark matter (PartType1: Coordinates, masses from MassTable) 2 + 0 + 3, piece 1
      without a PartType1 group, as writers leave it
  snap_005.0.hdf5 ... snap_005.2.hdf5   the next snapshot (x shifted by 1)
  single_004.hdf5    snap_004's particles in one file (NumFilesPerSnapshot 1)
  lying_004.0.hdf5 ... lying_004.2.hdf5   snap_004 with NumPart_Total[0] 13 (it holds 12)
  truth.txt          per snapshot and part type, h5py's concatenation of the pieces:
      "snapshot STEM type T n N", then N lines "x y z h m vy" (%.17g; h, m, vy 0 for
      dark matter, whose mass is the MassTable entry)
"""
import os, shutil, sys

try:
    import h5py
    import numpy as np
except ImportError:
    print("h5py and numpy are needed: skipped")
    sys.exit(77)

out = sys.argv[1]
os.makedirs(out, exist_ok=True)
rng = np.random.default_rng(23)
GAS, DM = [5, 3, 4], [2, 0, 3]
MASS_DM = 0.75


def particles():
    gas = {"Coordinates": rng.random((sum(GAS), 3)) * 8.0,
           "SmoothingLength": (0.6 + 0.5 * rng.random(sum(GAS))).astype(np.float32),
           "Masses": (1.0 + rng.random(sum(GAS))).astype(np.float32),
           "Velocities": rng.normal(size=(sum(GAS), 3)).astype(np.float32)}
    dm = {"Coordinates": (rng.random((sum(DM), 3)) * 8.0).astype(np.float32)}
    return gas, dm


def header(f, this_file, files):
    h = f.create_group("Header")
    h.attrs["NumPart_ThisFile"] = np.array(this_file + [0, 0, 0, 0], dtype=np.uint32)
    h.attrs["NumPart_Total"] = np.array([sum(GAS), sum(DM), 0, 0, 0, 0], dtype=np.uint32)
    h.attrs["NumPart_Total_HighWord"] = np.zeros(6, dtype=np.uint32)
    h.attrs["NumFilesPerSnapshot"] = np.int32(files)
    h.attrs["MassTable"] = np.array([0.0, MASS_DM, 0, 0, 0, 0])


def write(path, gas, dm, lo, hi, dlo, dhi, files):
    with h5py.File(path, "w") as f:
        header(f, [hi - lo, dhi - dlo], files)
        g = f.create_group("PartType0")
        for k, v in gas.items():
            g[k] = v[lo:hi]
        if dhi > dlo:
            f.create_group("PartType1")["Coordinates"] = dm["Coordinates"][dlo:dhi]


with open(os.path.join(out, "truth.txt"), "w") as t:
    for snap, shift in (("snap_004", 0.0), ("snap_005", 1.0)):
        gas, dm = particles()
        gas["Coordinates"][:, 0] += shift
        names = []
        for k in range(3):
            name = os.path.join(out, "%s.%d.hdf5" % (snap, k))
            write(name, gas, dm, sum(GAS[:k]), sum(GAS[:k + 1]), sum(DM[:k]), sum(DM[:k + 1]), 3)
            names.append(name)
        if snap == "snap_004":
            write(os.path.join(out, "single_004.hdf5"), gas, dm, 0, sum(GAS), 0, sum(DM), 1)
        # the truth: what h5py reads back from the pieces, concatenated
        for ptype in (0, 1):
            cols = []
            for name in names:
                with h5py.File(name, "r") as f:
                    if f["Header"].attrs["NumPart_ThisFile"][ptype] == 0:
                        continue
                    g = f["PartType%d" % ptype]
                    x = g["Coordinates"][...]
                    zero = np.zeros(len(x))
                    h = g["SmoothingLength"][...] if "SmoothingLength" in g else zero
                    m = g["Masses"][...] if "Masses" in g else zero + MASS_DM
                    vy = g["Velocities"][:, 1] if "Velocities" in g else zero
                    cols.append(np.column_stack([x, h, m, vy]))
            a = np.concatenate(cols)
            t.write("snapshot %s type %d n %d\n" % (snap, ptype, len(a)))
            for row in a:
                t.write(" ".join("%.17g" % v for v in row) + "\n")
for k in range(3):
    name = os.path.join(out, "lying_004.%d.hdf5" % k)
    shutil.copy(os.path.join(out, "snap_004.%d.hdf5" % k), name)
    with h5py.File(name, "a") as f:
        f["Header"].attrs["NumPart_Total"] = np.array([13, sum(DM), 0, 0, 0, 0], dtype=np.uint32)
