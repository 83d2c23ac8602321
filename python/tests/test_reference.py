"""render() against render_reference() (the library's double-precision direct
method): the bounds of the C suite's render tests at alpha_ext = 1."""
import numpy as np

import rbfvol


def test_render_matches_reference(cloud):
    xyz, radii, values = cloud
    s = rbfvol.Scene(xyz, radii, values, fields=np.arange(300) % 2)
    cam = rbfvol.Camera.look_at((0.5, 0.4, 2.0), (0.5, 0.5, 0.5), fovy=42)
    tfs = ["viridis", rbfvol.constant_color((1, 0.5, 0.2), 0, 2, 0, 10)]
    kw = dict(dt=0.015, sigma=2.5, alpha_ext=1.0, threads=2)
    img = s.render(cam, tfs, 40, 32, **kw)
    ref, st = s.render_reference(cam, tfs, 40, 32, return_stats=True, **kw)
    assert st["isa"] == "reference"
    assert img[..., 3].max() > 0.3
    err = img.astype(np.float64) - ref
    assert np.sqrt(np.mean(err ** 2)) <= 1e-5
    assert np.abs(err).max() <= 2e-3
