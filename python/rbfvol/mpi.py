"""Rendering particles spread over the ranks of an MPI job, from an mpi4py
communicator (docs/python.md "MPI"; the C layer is docs/distributed.md).

Every rank calls render() with the particles it holds (any distribution, none
on some ranks); the library cuts space into one brick per rank, moves the
particles and their ghosts there, renders each brick's share of every ray and
composites the shares in visibility order. The image, on `root`, equals a
single-process render of all the particles to float rounding (alpha_ext = 1;
within 1 - alpha_ext with early termination). Available when the package was
built against MPI with mpi4py importable (`rbfvol.mpi.available`)."""
import numpy as np

from . import _core
from .camera import Camera
from .scene import _count, _field_ids, _float_array, _image_size, _per_particle, _real
from .transfer import TransferFunction

available = bool(getattr(_core, "HAVE_MPI", False))
_COMPOSITORS = {"reduce": 0, "reduce_scatter": 1}


def render(comm, positions, radii=1.0, values=1.0, fields=None, *, num_fields=None,
           camera=None, transfer_functions=None, width=512, height=512, dt=None, root=0,
           compositor="reduce", ghost_sigma=None, **params):
    """Collective over comm (an mpi4py communicator): this rank's particles
    (positions (N, 3), N may be 0; radii, values a number or (N,) arrays;
    fields (N,) field ids and num_fields, the same on every rank). Returns the
    (height, width, 4) linear premultiplied RGBA image on root, None on the
    other ranks. transfer_functions: a TransferFunction or one per field (a
    colour map by name needs the whole scene's range: build it with
    rbfvol.colormap(name, v0, v1, a0, a1)). camera: a Camera, the same on every
    rank; None frames the box of every rank's supports (sigma times the radii)
    from the "iso" direction. dt: default half the largest radius over the
    ranks. compositor: "reduce" (MPI_Reduce with the over operator) or
    "reduce_scatter". ghost_sigma: the ghosts' width in radii (default the
    render's sigma). Other keywords are render parameters as Scene.render's.
    Arguments must agree over the ranks (checked: a difference raises RbfError
    on every rank naming it), and a failure on any rank raises on every rank."""
    if not available:
        raise RuntimeError("rbfvol was built without MPI: install Open MPI (or MPICH) and "
                           "mpi4py, then reinstall the package")
    from mpi4py import MPI
    if not isinstance(comm, MPI.Comm):
        raise TypeError(f"comm must be an mpi4py communicator, got {type(comm).__name__}")
    width, height = _image_size(width, height)
    if not isinstance(compositor, str) or compositor not in _COMPOSITORS:
        raise ValueError(f"compositor must be one of {list(_COMPOSITORS)}, got {compositor!r}")
    root = _count(root, "root", 0)
    xyz = _float_array(positions, "positions", lambda s: len(s) == 2 and s[1] == 3,
                       "(N, 3)", np.float64)
    n = xyz.shape[0]
    r = _per_particle(radii, n, "radii")
    v = _per_particle(values, n, "values")
    ids = None if fields is None else _field_ids(fields)
    nf = _count(num_fields, "num_fields", 1) if num_fields is not None else 1
    if ids is not None and num_fields is None:
        raise ValueError("fields needs num_fields (the same on every rank)")
    tfs = transfer_functions
    if isinstance(tfs, TransferFunction):
        tfs = [tfs]
    if not isinstance(tfs, (list, tuple)) or not tfs or \
            not all(isinstance(t, TransferFunction) for t in tfs):
        raise TypeError("transfer_functions must be a TransferFunction or a list of them "
                        "(a colour map by name needs the whole scene's range: "
                        "rbfvol.colormap(name, v0, v1, a0, a1))")
    sigma = _real(params.get("sigma", 2.0), "sigma")
    # what every rank must know of the whole scene: the supports' box, the largest radius
    r_max_local = (float(r) if isinstance(r, float) else (float(r.max()) if n else 0.0))
    r_max = comm.allreduce(r_max_local if n else 0.0, op=MPI.MAX)
    if camera is None:
        rr = r if isinstance(r, float) else (r[:, None] if n else 0.0)
        lo = (xyz - sigma * rr).min(axis=0) if n else np.full(3, np.inf)
        hi = (xyz + sigma * rr).max(axis=0) if n else np.full(3, -np.inf)
        lo, hi = comm.allreduce(lo, op=MPI.MIN), comm.allreduce(hi, op=MPI.MAX)
        if not np.all(np.isfinite(lo)):
            raise ValueError("no rank holds a particle")
        camera = Camera.fit((tuple(lo), tuple(hi)), aspect=width / height)
    elif not isinstance(camera, Camera):
        raise TypeError(f"camera must be a rbfvol.Camera or None, got {type(camera).__name__}")
    params = dict(params, width=width, height=height,
                  dt=_real(dt, "dt") if dt is not None else 0.5 * (r_max or 1.0))
    gs = sigma if ghost_sigma is None else _real(ghost_sigma, "ghost_sigma")
    return _core.mpi_render(comm, xyz, None if isinstance(r, float) else r,
                            r if isinstance(r, float) else 1.0,
                            None if isinstance(v, float) else v, v if isinstance(v, float) else 1.0,
                            ids, nf, camera._as_tuple(), [t.points for t in tfs], params, root,
                            _COMPOSITORS[compositor], float(gs))


__all__ = ["available", "render"]
