"""Projection mode (column density): one particle against the closed form, the
BVH path against the library's double reference, and the colour mapping."""
import math

import numpy as np
import pytest

import rbfvol


def test_one_particle_column_density_is_closed_form():
    r, k, kappa, sigma = 0.3, 2.0, 1.5, 3.0
    s = rbfvol.Scene(np.zeros((1, 3)), radii=r, values=k)
    cam = rbfvol.Camera.look_at((0, 0, 5), (0, 0, 0), projection="orthographic", height=4.0)
    p = s.render_projection(cam, 33, 33, sigma=sigma, kappa=kappa)
    assert p.shape == (33, 33, 1) and p.dtype == np.float32
    # the centre pixel's ray passes through the particle: P = kappa k r sqrt(2 pi) erf(sigma/sqrt 2)
    expect = kappa * k * r * math.sqrt(2 * math.pi) * math.erf(sigma / math.sqrt(2))
    assert p[16, 16, 0] == pytest.approx(expect, rel=1e-5)
    assert p[0, 0, 0] == 0.0  # 2 world units away: outside sigma r


def test_projection_matches_reference_and_colorizes(cloud):
    xyz, radii, values = cloud
    s = rbfvol.Scene(xyz, radii, values, fields=np.arange(300) % 2)
    cam = rbfvol.Camera.look_at((0.5, 0.4, 2.0), (0.5, 0.5, 0.5), fovy=42)
    p, st = s.render_projection(cam, 40, 32, sigma=2.5, return_stats=True)
    ref = s.render_projection(cam, 40, 32, sigma=2.5, reference=True)
    assert p.shape == ref.shape == (32, 40, 2) and ref.dtype == np.float64
    assert p.max() > 0.05
    assert np.abs(p - ref).max() <= 1e-5 * ref.max()
    img = rbfvol.colorize_projection(p, rbfvol.colormap("viridis", 0.0, float(p.max()), 0.0, 1.0),
                                     field=1)
    assert img.shape == (32, 40, 4) and img.dtype == np.float32
    # A follows the value linearly (a0 = 0 .. a1 = 1 over 0 .. max), clamped to [0, 1]
    assert np.allclose(img[..., 3], np.clip(p[..., 1] / p.max(), 0, 1), atol=1e-5)
    with pytest.raises(rbfvol.RbfError):
        rbfvol.colorize_projection(p, "viridis", field=2)


def test_kernel_keyword(cloud):
    s = rbfvol.Scene(*cloud)
    img, st = s.render_reference(width=16, height=16, kernel="smooth", return_stats=True)
    assert st["kernel"] == "smooth" and img[..., 3].max() > 0
    with pytest.raises(rbfvol.RbfError, match="RBF_ERR_BAD_PARAMETER"):
        s.render(width=16, height=16, kernel="boxy")
