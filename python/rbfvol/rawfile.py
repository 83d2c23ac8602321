"""The raw particle layout `.rbfp` of rbfrender (docs/tools.md), so particles
made in Python can be rendered by the C tools: `rbfrender --file f.rbfp`."""
import struct

import numpy as np


def write_rbfp(path, positions, radii=1.0, values=1.0, fields=None, num_fields=None):
    """Writes positions (N, 3), radii and values (scalars or (N,)), field ids
    ((N,) or None) little-endian as float32 / uint32, as rbfrender reads them."""
    xyz = np.ascontiguousarray(positions, dtype="<f4")
    if xyz.ndim != 2 or xyz.shape[1] != 3:
        raise ValueError(f"positions must have shape (N, 3), got {xyz.shape}")
    n = xyz.shape[0]
    flags, tail = 0, []
    const = []
    for bit, a in ((1, radii), (2, values)):
        if np.ndim(a) == 0:
            const.append(float(a))
        else:
            const.append(1.0)
            flags |= bit
            tail.append(np.ascontiguousarray(a, dtype="<f4").reshape(n))
    m = 1
    if fields is not None:
        ids = np.ascontiguousarray(fields, dtype="<u4").reshape(n)
        m = int(num_fields) if num_fields is not None else int(ids.max()) + 1
        flags |= 4
        tail.append(ids)
    with open(path, "wb") as f:
        f.write(struct.pack("<4sIQIIff", b"RBFP", 1, n, flags, m, const[0], const[1]))
        f.write(xyz.tobytes())
        for a in tail:
            f.write(a.tobytes())
