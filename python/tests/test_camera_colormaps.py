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


@pytest.mark.parametrize("view", [None, "z", "-x", "y"])
@pytest.mark.parametrize("w,h", [(64, 64), (96, 48), (40, 80)])
def test_fit_frames_the_supports_at_fill(view, w, h):
    # the fit's rule (rbf_camera_fit): the supports' silhouettes span `fill` of
    # the limiting image axis, centred; with the Gaussian truncated at sigma r
    # the covered pixels are exactly the union of those silhouettes
    rng = np.random.default_rng(2)
    xyz = rng.random((3000, 3)) * (3.0, 2.0, 1.0) + 100.0
    s = rbfvol.Scene(xyz, radii=0.05)
    fill = 0.8
    cam = rbfvol.Camera.fit(s, view=view, aspect=w / h, fill=fill)
    a = s.render(cam, rbfvol.colormap("grey", 0, 1, 0, 40), w, h, dt=0.01)[..., 3]
    border = np.concatenate([a[0], a[-1], a[:, 0], a[:, -1]])
    assert border.max() == 0.0  # nothing cut off at the edges
    rows, cols = np.nonzero(a > 0.0)
    span_r, span_c = (np.ptp(rows) + 1) / h, (np.ptp(cols) + 1) / w
    limiting = max(span_r, span_c)
    assert fill - 2.5 / min(w, h) <= limiting <= fill + 1.0 / min(w, h), (span_r, span_c)
    # centred: the margins on each side of the limiting axis differ by a pixel at most
    lo, hi, n = (rows.min(), rows.max(), h) if span_r >= span_c else (cols.min(), cols.max(), w)
    assert abs(lo - (n - 1 - hi)) <= 1


def test_fit_takes_the_azimuth_orbit_and_a_box():
    s = rbfvol.Scene(np.random.default_rng(1).random((500, 3)), radii=0.05)
    a = s.camera(azimuth=90, elevation=0)  # from +x (about +y, starting at +z)
    d = np.subtract(a.eye, a.target)
    assert d[0] > 0 and abs(d[1]) < 1e-9 * np.linalg.norm(d) and abs(d[2]) < 1e-9 * np.linalg.norm(d)
    # a (lo, hi) box is framed by its corners: the unit cube's from +z, orthographic,
    # shows its unit face at fill of the square image
    c = rbfvol.Camera.fit(((0, 0, 0), (1, 1, 1)), view="z", fill=0.5)
    assert c.projection == "orthographic" and np.isclose(c.height, 2.0)
    assert np.allclose(c.target[:2], (0.5, 0.5))
    with pytest.raises(ValueError, match="view or azimuth"):
        rbfvol.Camera.fit(s, view="z", azimuth=10)
    with pytest.raises(rbfvol.RbfError, match="nope"):
        rbfvol.Camera.fit(s, view="nope")
    with pytest.raises(ValueError, match="fill"):
        rbfvol.Camera.fit(s, fill=1.5)


@pytest.mark.parametrize("name,args", [("si8.xyz", []), ("si8.xyz", ["--view", "-y"]),
                                       ("select_adk.pdb.gz", ["--view", "x", "--up", "0,0,1"])])
def test_default_camera_is_rbfrenders(tmp_path, name, args):
    # Python frames a file as rbfrender does: the same library fit, the same camera
    import json
    import os
    import subprocess
    from conftest import REPO, need
    exe = os.environ.get("RBFRENDER", str(REPO / "build" / "tools" / "rbfrender"))
    need(os.access(exe, os.X_OK), f"rbfrender not built at {exe} (build the C tools, or set RBFRENDER)")
    path = REPO / "tests" / "io" / "data" / name
    subprocess.run([exe, "--file", str(path), "--width", "160", "--height", "120",
                    "--save-scene", str(tmp_path / "s.json"), "-o", str(tmp_path / "s.png")] + args,
                   check=True, capture_output=True)
    want = json.loads((tmp_path / "s.json").read_text())["camera"]
    view = args[args.index("--view") + 1] if "--view" in args else None
    up = tuple(float(x) for x in args[args.index("--up") + 1].split(",")) if "--up" in args else None
    cam = rbfvol.Camera.fit(rbfvol.read_file(str(path)), view=view, up=up, aspect=160 / 120)
    assert cam.projection == want["projection"]
    scale = np.linalg.norm(np.subtract(want["eye"], want["look_at"]))
    for got, key in ((cam.eye, "eye"), (cam.target, "look_at"), (cam.up, "up")):
        assert np.allclose(got, want[key], rtol=0, atol=1e-7 * max(scale, 1.0)), key  # float inputs
    assert np.isclose(cam.fovy, want["fovy"]) and np.isclose(cam.height, want["height"], rtol=1e-6)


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
