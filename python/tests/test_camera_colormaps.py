"""Cameras (look_at, orbit, fit) and colour maps (library built-ins, matplotlib)."""
import numpy as np
import pytest

import rbfvol


def test_orbit_and_look_at():
    c = rbfvol.Camera.orbit((1, 2, 3), 5.0, azimuth=90, elevation=0)
    assert np.allclose(c.eye, (6, 2, 3)) and np.allclose(c.target, (1, 2, 3))
    c = rbfvol.Camera.orbit((0, 0, 0), 2.0, azimuth=0, elevation=30)
    assert np.allclose(c.eye, (0, 1.0, np.sqrt(3)))
    with pytest.raises(ValueError):
        rbfvol.Camera.look_at((0, 0), (0, 0, 1))


@pytest.mark.parametrize("projection", ["perspective", "orthographic"])
@pytest.mark.parametrize("w,h", [(64, 64), (96, 48), (40, 80)])
def test_fit_frames_the_whole_scene(projection, w, h):
    rng = np.random.default_rng(2)
    xyz = rng.random((3000, 3)) * 3.0 + 100.0  # a cube: its bounding sphere is tight
    s = rbfvol.Scene(xyz, radii=0.05)
    cam = s.camera(azimuth=20, elevation=15, projection=projection, aspect=w / h)
    a = s.render(cam, rbfvol.colormap("grey", 0, 1, 0, 40), w, h)[..., 3]
    border = np.concatenate([a[0], a[-1], a[:, 0], a[:, -1]])
    assert border.max() < 1e-3  # nothing cut off at the edges
    rows, cols = np.nonzero(a > 0.01)
    # and fills the narrower axis well: a cube's face spans >= 1/sqrt(3) of the
    # diameter of its bounding sphere, which fit() makes 1/1.05 of that axis
    span = (np.ptp(rows) + 1) / h if w >= h else (np.ptp(cols) + 1) / w
    assert span > 0.5


def test_builtin_viridis_equals_matplotlib_viridis():
    matplotlib = pytest.importorskip("matplotlib")
    lib = rbfvol.colormap("viridis", 0.0, 2.0, 0.0, 5.0).points
    mpl = rbfvol.from_matplotlib(matplotlib.colormaps["viridis"], 0.0, 2.0, 0.0, 5.0).points
    assert lib[0, 0] == mpl[0, 0] == 0.0 and lib[-1, 0] == mpl[-1, 0] == 2.0
    assert np.allclose(lib[:, 4], 2.5 * lib[:, 0]) and np.allclose(mpl[:, 4], 2.5 * mpl[:, 0])
    # both linear light; sRGB-encoded at matplotlib's 256 colours they agree within 1/255
    x = np.linspace(0.0, 2.0, 256)
    enc = [rbfvol.to_srgb8(np.dstack([np.interp(x, p[:, 0], p[:, c]) for c in (1, 2, 3)]
                                     + [np.ones((1, 256))]))[0, :, :3].astype(int) for p in (lib, mpl)]
    assert np.abs(enc[0] - enc[1]).max() <= 1


def test_colormap_names_and_objects_render():
    matplotlib = pytest.importorskip("matplotlib")
    s = rbfvol.Scene(np.random.default_rng(0).random((500, 3)), radii=0.05)
    for tf in ("inferno", "heat", "grey", "magma", matplotlib.colormaps["plasma"]):
        img = s.render(transfer_functions=tf, width=16, height=16)
        assert img[..., 3].max() > 0.01, tf
    # an unknown name is the package's ValueError naming it, not matplotlib's KeyError
    with pytest.raises(ValueError, match="no-such-map"):
        rbfvol.colormap("no-such-map")


def test_paraview_json_colormap(tmp_path):
    p = tmp_path / "maps.json"
    p.write_text('[{"Name": "two", "RGBPoints": [0, 1, 0, 0, 1, 0, 0, 1]}]')
    tf = rbfvol.colormap(str(p) + ":two", 0.0, 4.0, 0.0, 2.0)
    assert tf.points[0, 0] == 0.0 and tf.points[-1, 0] == 4.0
    assert np.allclose(tf.points[0, 1:4], (1, 0, 0)) and np.allclose(tf.points[-1, 1:4], (0, 0, 1))
    with pytest.raises(rbfvol.RbfError):
        rbfvol.colormap(str(tmp_path / "missing.json"))


def test_to_srgb8_and_display():
    img = np.zeros((2, 2, 4), np.float32)
    img[0, 0] = (0.5, 0.0, 0.0, 0.5)
    img[1, 1] = (1.0, 1.0, 1.0, 1.0)
    out = rbfvol.to_srgb8(img, background=(0, 0, 1, 1))
    assert tuple(out[0, 0]) == (188, 0, 188, 255)  # 0.5 linear -> sRGB 0.7354; 0.5 of the blue
    assert tuple(out[1, 1]) == (255, 255, 255, 255)
    assert tuple(out[0, 1]) == (0, 0, 255, 255)
    png = rbfvol.display(img)
    assert png[:8] == b"\x89PNG\r\n\x1a\n"


def test_library_names_are_the_library_maps():
    """colormap() takes every name rbf_colormap_names lists, as rbfrender does:
    the library's points, the ramps included (cool starts transparent black,
    where matplotlib's cool is cyan)."""
    from rbfvol import _core
    names = [n.strip() for n in _core.colormap_names().split(",")]
    assert {"viridis", "cool", "rainbow", "diverging"} <= set(names)
    for name in names:
        tf = rbfvol.colormap(name, -1.0, 2.0, 0.0, 3.0)
        np.testing.assert_array_equal(tf.points, _core.colormap_builtin(name, -1.0, 2.0, 0.0, 3.0))
    cool = rbfvol.colormap("cool").points
    assert cool.shape == (33, 5) and np.all(cool[0, 1:] == 0.0)
    np.testing.assert_allclose(cool[16, 1:4], (0.0, 1.0, 1.0), atol=1e-6)
