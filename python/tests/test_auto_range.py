"""Colour maps given by name span ranges chosen from the data (Scene.auto_range,
the choice rbfrender makes for a file). In a close-packed crystal the kernels of
the 12 neighbours overlap, so the field sums to nearly three times one atom's
peak: the old default (values 0 .. one atom's peak, extinction 1 / radius) made
such a crystal one saturated, opaque block. The truth here is Phi summed by brute force over every atom
(numpy) at points inside the crystal."""
import numpy as np
import pytest

import rbfvol
from conftest import need

SIGMA = 2.0


def _copper():
    try:
        from ase.build import bulk
    except ImportError:
        need(False, "ase is not installed (python/setup_python.sh installs it)")
    return bulk("Cu", "fcc", a=3.61, cubic=True).repeat((6, 6, 6))  # 864 atoms, 21.7 A a side


def _phi(xyz, radius, points):
    """Phi = sum of exp(-d^2 / 2 r^2) over the atoms within SIGMA r (kappa 1, value 1)."""
    d2 = ((points[:, None, :] - xyz[None, :, :]) ** 2).sum(axis=-1)
    w = np.exp(-d2 / (2.0 * radius * radius))
    return np.where(d2 < (SIGMA * radius) ** 2, w, 0.0).sum(axis=1)


def test_dense_crystal_range_reaches_the_field():
    atoms = _copper()
    s = rbfvol.from_ase(atoms, by_element=False)
    xyz = atoms.get_positions()
    radius = float(rbfvol.element_radius("Cu"))
    cam = s.camera(30.0, 20.0, sigma=SIGMA)
    v0, v1, a0, a1 = s.auto_range(cam, 128, 128, sigma=SIGMA)[0]
    lo, hi = xyz.min(axis=0), xyz.max(axis=0)
    pts = lo + (hi - lo) * (0.2 + 0.6 * np.random.default_rng(3).random((3000, 3)))
    phi = _phi(xyz, radius, pts)
    nonzero = phi[phi > 0]
    assert v0 == 0.0 and a0 == 0.0 and a1 > 0.0
    # the range reaches the field's values inside the crystal ...
    assert np.quantile(nonzero, 0.5) <= v1 <= 1.05 * nonzero.max()
    # ... which one atom's peak (the old default) does not
    assert s.default_range()[1] < 0.5 * v1


def test_dense_crystal_image_is_not_one_opaque_block():
    """The automatic opacity aims the median ray that meets the crystal at opacity
    0.78 (docs/tools.md); one atom's peak made nearly every ray opaque."""
    atoms = _copper()
    s = rbfvol.from_ase(atoms, by_element=False)
    cam = s.camera(30.0, 20.0, sigma=SIGMA)
    auto = s.render(cam, "viridis", 96, 96, sigma=SIGMA, threads=1)
    old = s.render(cam, rbfvol.colormap("viridis", *s.default_range()), 96, 96, sigma=SIGMA,
                   threads=1)
    med = []
    for img in (auto, old):
        a = img[..., 3]
        covered = a > 0.05
        assert covered.mean() > 0.1  # the crystal is in view
        med.append(float(np.median(a[covered])))
    print(f"median opacity of covered pixels: auto {med[0]:.3f}, one atom's peak {med[1]:.3f}")
    assert 0.6 <= med[0] <= 0.95
    assert med[1] > 0.98


def test_per_field_ranges_follow_each_field():
    """A dense field and a sparse one: each spans its own values (as rbfrender)."""
    rng = np.random.default_rng(5)
    dense = rng.random((4000, 3))
    sparse = rng.random((60, 3))
    xyz = np.vstack([dense, sparse]).astype(np.float32)
    fields = np.r_[np.zeros(4000, np.uint32), np.ones(60, np.uint32)]
    s = rbfvol.Scene(xyz, 0.05, 1.0, fields)
    ranges = s.auto_range(width=64, height=64, sigma=SIGMA)
    assert len(ranges) == 2
    assert ranges[0][1] > 3.0 * ranges[1][1]  # the dense field sums higher
    assert ranges[1][1] < 2.0                 # mostly lone particles: near one peak


def test_nothing_in_view_keeps_the_default():
    s = rbfvol.Scene(np.zeros((1, 3), np.float32), 0.1, 2.0)
    away = rbfvol.Camera.look_at((0, 0, 5), (0, 0, 10))  # looking away from the particle
    assert s.auto_range(away, 16, 16) == [s.default_range()]


def test_data_far_from_the_origin_gets_the_same_range():
    atoms = _copper()
    near = rbfvol.from_ase(atoms, by_element=False)
    shifted = atoms.copy()
    shifted.translate((1e7, -3e6, 2e7))
    far = rbfvol.from_ase(shifted, by_element=False)
    r_near = near.auto_range(near.camera(30.0, 20.0), 64, 64)[0]
    r_far = far.auto_range(far.camera(30.0, 20.0), 64, 64)[0]
    assert r_far == pytest.approx(r_near, rel=2e-2)
