"""Run under mpirun by test_mpi.py: every rank renders its slice of one scene
with rbfvol.mpi.render; rank 0 compares the image with Scene.render of the
whole scene (one process) and writes the verdict as JSON to argv[1]."""
import json
import sys

import numpy as np
from mpi4py import MPI

import rbfvol
import rbfvol.mpi

comm = MPI.COMM_WORLD
rank, size = comm.Get_rank(), comm.Get_size()
rng = np.random.default_rng(7)
n = 6000
xyz = np.concatenate([rng.normal(0.0, 1.0, (n // 2, 3)), rng.random((n - n // 2, 3)) * 6 - 3])
radii = rng.uniform(0.08, 0.3, n).astype(np.float32)
values = rng.uniform(0.5, 2.0, n).astype(np.float32)
fields = (rng.random(n) < 0.3).astype(np.uint32)
tfs = [rbfvol.colormap("viridis", 0.0, 2.0, 0.0, 6.0), rbfvol.colormap("heat", 0.0, 2.0, 0.0, 3.0)]
W, H = 96, 72
params = dict(alpha_ext=1.0, threads=1)
cam = rbfvol.Camera.fit(((-3.5, -3.5, -3.5), (3.5, 3.5, 3.5)), view="iso", aspect=W / H)
# rank k holds a scrambled stripe of the particles (any initial distribution)
mine = np.arange(n)[np.arange(n) * 7919 % size == rank]
out = {"ranks": size}
for compositor in ("reduce", "reduce_scatter"):
    img = rbfvol.mpi.render(comm, xyz[mine], radii[mine], values[mine], fields[mine],
                            num_fields=2, camera=cam, transfer_functions=tfs, width=W,
                            height=H, dt=0.05, compositor=compositor, **params)
    if rank == 0:
        whole = rbfvol.Scene(xyz, radii, values, fields, num_fields=2)
        want = whole.render(cam, tfs, W, H, dt=0.05, **params)
        out[compositor] = float(np.abs(img - want).max())
        out["peak_alpha"] = float(want[..., 3].max())
    else:
        out[compositor + "_none"] = img is None
# a NaN on the last rank only: every rank raises the library's error, naming the rank
bad = xyz[mine].copy()
if rank == size - 1 and len(bad):
    bad[0, 0] = np.nan
try:
    rbfvol.mpi.render(comm, bad, radii[mine], camera=cam, transfer_functions=tfs[0],
                      width=W, height=H, dt=0.05)
    out["nan"] = "no error"
except rbfvol.RbfError as e:
    out["nan"] = [e.status, str(e)]
# a camera that differs on one rank is refused on every rank
other = rbfvol.Camera.fit(((-3.5, -3.5, -3.5), (3.5, 3.5, 3.5)), view="z" if rank == size - 1 else "iso",
                          aspect=W / H)
try:
    rbfvol.mpi.render(comm, xyz[mine], radii[mine], camera=other, transfer_functions=tfs[0],
                      width=W, height=H, dt=0.05)
    out["camera"] = "no error"
except rbfvol.RbfError as e:
    out["camera"] = [e.status, str(e)]
everyone = comm.gather(out, root=0)
if rank == 0:
    with open(sys.argv[1], "w") as f:
        json.dump(everyone, f)
