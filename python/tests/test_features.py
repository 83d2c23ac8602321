"""Shading, colour by attribute and field subsets (rbf_render_params' lighting,
attribute_colormap, visible_fields): the packet renderer through Python against
the library's double reference with the same keywords, and each keyword changes
the image (so it reaches the library)."""
import numpy as np
import pytest

import rbfvol

KW = dict(dt=0.015, sigma=2.5, alpha_ext=1.0, threads=2)

# a library feature, not a prerequisite of the machine: skipped even in strict mode
pytestmark = pytest.mark.skipif(not rbfvol.HAS_ANALYSIS,
                                reason="the library has no shading / attribute colouring yet")


def close(img, ref):
    err = img.astype(np.float64) - ref
    return np.sqrt(np.mean(err ** 2)) <= 1e-4 and np.abs(err).max() <= 2e-2


@pytest.fixture
def two_fields(cloud):
    xyz, radii, values = cloud
    attr = xyz[:, 0].astype(np.float64) * 3.0 - 1.0  # an attribute that varies across the cloud
    s = rbfvol.Scene(xyz, radii, values, fields=np.arange(300) % 2, attribute=attr)
    cam = rbfvol.Camera.look_at((0.5, 0.4, 2.0), (0.5, 0.5, 0.5), fovy=42)
    tfs = ["viridis", rbfvol.constant_color((1, 0.5, 0.2), 0, 2, 0, 10)]
    return s, cam, tfs


def test_lighting_matches_reference(two_fields):
    s, cam, tfs = two_fields
    light = dict(lighting=True, light_dir=(1.0, 1.0, 0.5), ambient=0.2, diffuse=0.7,
                 specular=0.4, shininess=16)
    img = s.render(cam, tfs, 40, 32, **KW, **light)
    ref = s.render_reference(cam, tfs, 40, 32, **KW, **light)
    assert close(img, ref)
    assert np.abs(img - s.render(cam, tfs, 40, 32, **KW)).max() > 0.01  # lighting reached it
    with pytest.raises(rbfvol.RbfError):
        s.render(cam, tfs, 8, 8, lighting=True, light_dir=(np.nan, 0, 1))
    with pytest.raises(ValueError):
        s.render(cam, tfs, 8, 8, lighting=True, light_dir=(0, 1))


def test_attribute_colouring_matches_reference(two_fields):
    s, cam, tfs = two_fields
    img = s.render(cam, tfs, 40, 32, attribute_colormap="inferno", **KW)
    ref = s.render_reference(cam, tfs, 40, 32, attribute_colormap="inferno", **KW)
    assert close(img, ref)
    plain = s.render(cam, tfs, 40, 32, **KW)
    assert np.abs(img[..., :3] - plain[..., :3]).max() > 0.01
    assert np.array_equal(img[..., 3], plain[..., 3]) or np.abs(img[..., 3] - plain[..., 3]).max() < 1e-5
    bad = np.zeros(300)
    bad[5] = np.nan
    with pytest.raises(rbfvol.RbfError):
        s.update(attribute=bad)


def test_visible_fields_match_reference(two_fields):
    s, cam, tfs = two_fields
    img = s.render(cam, tfs, 40, 32, visible_fields=[1], **KW)
    ref = s.render_reference(cam, tfs, 40, 32, visible_fields=0b10, **KW)
    assert close(img, ref)
    assert np.abs(img - s.render(cam, tfs, 40, 32, **KW)).max() > 0.01
    with pytest.raises(ValueError):
        s.render(cam, tfs, 8, 8, visible_fields=[2])
