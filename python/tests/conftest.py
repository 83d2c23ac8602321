"""Shared helpers of the rbfvol Python tests.

RBFVOL_TEST_STRICT=1 (set by python/run_tests.sh, i.e. in CI) turns every
"cannot run here" skip into a failure, so CI never passes by skipping."""
import os
import pathlib

import numpy as np
import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]


def need(condition, reason):
    """Skip (or, in strict mode, fail) when a prerequisite is missing."""
    if not condition:
        if os.environ.get("RBFVOL_TEST_STRICT") == "1":
            pytest.fail("strict mode: " + reason)
        pytest.skip(reason)


@pytest.fixture
def cloud():
    """300 particles, per-particle radii and signed-positive values, in float32
    (so float64 copies convert back exactly)."""
    rng = np.random.default_rng(7)
    xyz = rng.random((300, 3)).astype(np.float32)
    radii = (0.04 + 0.03 * rng.random(300)).astype(np.float32)
    values = (0.5 + rng.random(300)).astype(np.float32)
    return xyz, radii, values


def small_render(scene, **kw):
    import rbfvol
    cam = rbfvol.Camera.look_at((0.5, 0.6, 2.2), (0.5, 0.5, 0.5), fovy=40)
    tf = rbfvol.colormap("viridis", 0.0, 2.0, 0.0, 8.0)
    args = dict(dt=0.02, sigma=2.5, threads=1)
    args.update(kw)
    return scene.render(cam, tf, 48, 40, **args)
