#!/usr/bin/env python3
"""Writes the two large stand-ins for real data the performance notes time
(docs/performance.md, "Real data"):

  silica_sphere.xyz   a beta-cristobalite SiO2 crystal (ASE, space group 227,
                      a = 7.16 A) cut to a sphere of --atoms atoms (default
                      650 000), XYZ with element symbols (Si, O: two fields,
                      covalent radii);
  cosmo_box.hdf5      a GADGET-style HDF5 snapshot of --particles gas particles
                      (default 2 100 000) in a 100-unit periodic box: a few
                      hundred NFW-like haloes with a power-law mass function
                      on a smooth background, SmoothingLength from the local
                      density (the 32 nearest neighbours' radius), Masses and
                      Density.

Deterministic from --seed. Needs numpy, ase and h5py.

    tools/scripts/bench/make_real_data.py --out /tmp/realdata [--only silica]
"""
import argparse
import os

import numpy as np


def silica_sphere(atoms, path):
    from ase.spacegroup import crystal
    a = 7.16
    cell = crystal(["Si", "O"], basis=[(0, 0, 0), (0.125, 0.125, 0.125)], spacegroup=227,
                   cellpar=[a, a, a, 90, 90, 90])
    per_cell = len(cell)
    radius_cells = (atoms / per_cell * 3.0 / (4.0 * np.pi)) ** (1.0 / 3.0)
    m = int(np.ceil(2.0 * radius_cells)) + 2
    block = cell.repeat((m, m, m))
    pos = block.get_positions()
    sym = np.array(block.get_chemical_symbols())
    centre = pos.mean(axis=0)
    d = np.linalg.norm(pos - centre, axis=1)
    keep = np.argsort(d, kind="stable")[:atoms]
    pos, sym = pos[keep], sym[keep]
    with open(path, "w") as f:
        f.write("%d\nbeta-cristobalite SiO2 sphere, %d atoms, a = %.2f A\n" % (atoms, atoms, a))
        lines = ["%s %.5f %.5f %.5f" % (s, x, y, z) for s, (x, y, z) in zip(sym, pos)]
        f.write("\n".join(lines))
        f.write("\n")
    return atoms, float(d[keep].max())


def cosmo_box(n, seed, path):
    import h5py
    rng = np.random.default_rng(seed)
    box = 100.0
    n_halo_parts = int(0.7 * n)
    n_bg = n - n_halo_parts
    # halo masses ~ M^-1.9 between 1 and 1000 (in particles / 100), NFW-like radial profile
    k = 400
    u = rng.random(k)
    masses = (1.0 - u * (1.0 - 1000.0 ** -0.9)) ** (-1.0 / 0.9)
    counts = np.floor(masses / masses.sum() * n_halo_parts).astype(np.int64)
    counts[0] += n_halo_parts - counts.sum()
    centres = rng.random((k, 3)) * box
    parts = [rng.random((n_bg, 3)) * box]
    for c, cnt in zip(centres, counts):
        rvir = 0.8 * (cnt / 1000.0) ** (1.0 / 3.0)
        conc = 8.0
        # r distributed as the NFW enclosed mass ~ ln(1+x) - x/(1+x), sampled by rejection-free
        # inverse on a table
        x = np.linspace(1e-4, conc, 2048)
        mx = np.log1p(x) - x / (1.0 + x)
        r = np.interp(rng.random(cnt) * mx[-1], mx, x) / conc * rvir
        v = rng.normal(size=(cnt, 3))
        v /= np.linalg.norm(v, axis=1)[:, None]
        parts.append((c + v * r[:, None]) % box)
    pos = np.concatenate(parts).astype(np.float32)
    # local density on a 128^3 grid: h = radius holding 32 neighbours
    g = 128
    idx = np.minimum((pos / box * g).astype(np.int64), g - 1)
    flat = (idx[:, 0] * g + idx[:, 1]) * g + idx[:, 2]
    cnt = np.bincount(flat, minlength=g ** 3).astype(np.float64)
    rho = cnt[flat] / (box / g) ** 3
    h = (32.0 / (4.0 / 3.0 * np.pi * rho)) ** (1.0 / 3.0)
    h = np.minimum(h, box / g * 2.0).astype(np.float32)
    with h5py.File(path, "w") as f:
        hd = f.create_group("Header")
        hd.attrs["NumPart_ThisFile"] = np.array([len(pos), 0, 0, 0, 0, 0], dtype=np.uint32)
        hd.attrs["NumPart_Total"] = np.array([len(pos), 0, 0, 0, 0, 0], dtype=np.uint32)
        hd.attrs["BoxSize"] = box
        hd.attrs["MassTable"] = np.zeros(6)
        p0 = f.create_group("PartType0")
        p0.create_dataset("Coordinates", data=pos)
        p0.create_dataset("SmoothingLength", data=h)
        p0.create_dataset("Masses", data=np.full(len(pos), 1.0 / len(pos), dtype=np.float32))
        p0.create_dataset("Density", data=(rho / rho.mean()).astype(np.float32))
    return len(pos), float(np.median(h))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default=".")
    ap.add_argument("--atoms", type=int, default=650000)
    ap.add_argument("--particles", type=int, default=2100000)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--only", choices=["silica", "cosmo"],
                    help="write only that file (default: both)")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    if a.only != "cosmo":
        n, r = silica_sphere(a.atoms, os.path.join(a.out, "silica_sphere.xyz"))
        print("silica_sphere.xyz: %d atoms, sphere radius %.1f A" % (n, r))
    if a.only != "silica":
        n, h = cosmo_box(a.particles, a.seed, os.path.join(a.out, "cosmo_box.hdf5"))
        print("cosmo_box.hdf5: %d particles, median smoothing length %.3f" % (n, h))


if __name__ == "__main__":
    main()
