"""Colour management against independent truth (docs/conventions.md, "Colour
spaces"): an opaque region of one colour-map colour, saved with save_png,
holds matplotlib's own 8-bit colour of that map (cmap(x, bytes=True)) within
+-1, for the library's built-ins and for matplotlib maps; rbfrender's PNG of
the same region agrees; the sRGB transfer against its closed form; element
colours against Jmol's published table.

The region: particles with one attribute value a take the map's colour at a
exactly (the kernel-weighted mean of equal values is that value); an
extinction of 1e3 per unit length over a support 4 wide hides the background."""
import os
import subprocess

import numpy as np
import pytest

import rbfvol
from rbfvol.transfer import srgb_to_linear

matplotlib = pytest.importorskip("matplotlib")
import matplotlib.image  # noqa: E402

KS = (0, 3, 26, 64, 95, 128, 160, 191, 230, 254, 255)  # x = k/255: matplotlib's colour k
OPAQUE = rbfvol.TransferFunction([[0.0, 0, 0, 0, 0.0], [0.1, 0, 0, 0, 1000.0]])
# our name -> matplotlib's
MAPS = {"viridis": "viridis", "inferno": "inferno", "heat": "hot", "grey": "gray",
        "magma": "magma", "plasma": "plasma", "cividis": "cividis", "turbo": "turbo"}


def region_scene(a):
    # the coloured particle at the origin; two far away span the attribute range [0, 1]
    xyz = np.array([[0.0, 0, 0], [100.0, 0, 0], [200.0, 0, 0]])
    return rbfvol.Scene(xyz, radii=1.0, values=1.0, attribute=np.array([a, 0.0, 1.0]))


CAMERA = rbfvol.Camera.look_at((0, 0, 10), (0, 0, 0), up=(0, 1, 0), projection="orthographic",
                               height=0.5)


def png_centre(path):
    img = matplotlib.image.imread(path)
    h, w = img.shape[:2]
    return np.rint(255 * img[h // 2, w // 2, :3]).astype(int), img[h // 2, w // 2]


@pytest.mark.parametrize("ours", sorted(MAPS))
def test_opaque_region_png_equals_matplotlib(tmp_path, ours):
    cm = matplotlib.colormaps[MAPS[ours]]
    for k in KS:
        img = region_scene(k / 255.0).render(CAMERA, OPAQUE, 5, 5, dt=0.01, alpha_ext=1.0,
                                             threads=1, attribute_colormap=ours)
        path = tmp_path / f"{ours}_{k}.png"
        rbfvol.save_png(path, img)
        got, px = png_centre(path)
        want = np.array(cm(k / 255.0, bytes=True)[:3], dtype=int)
        assert np.abs(got - want).max() <= 1, (ours, k, got, want)
        assert px.shape[0] == 3 or px[3] == 1.0


def rbfrender_path():
    from conftest import REPO
    p = os.environ.get("RBFRENDER", str(REPO / "build" / "tools" / "rbfrender"))
    if not os.access(p, os.X_OK):
        pytest.skip(f"rbfrender not built at {p}")
    return p


@pytest.mark.parametrize("ours", ["viridis", "inferno", "heat", "grey"])
def test_rbfrender_png_equals_save_png_and_matplotlib(tmp_path, ours):
    exe = rbfrender_path()
    cm = matplotlib.colormaps[MAPS[ours]]
    for k in (0, 95, 191, 255):
        a = k / 255.0
        f = tmp_path / "region.xyz"
        f.write_text("3\nProperties=species:S:1:pos:R:3:q:R:1\n"
                     f"C 0 0 0 {a:.9f}\nC 100 0 0 0\nC 200 0 0 1\n")
        out = tmp_path / f"r_{ours}_{k}.png"
        subprocess.run([exe, "--file", str(f), "--color-by", "q", "--color-map", ours,
                        "--color-range", "0:1", "--range", "0:0.001", "--opacity", "1000",
                        "--alpha-ext", "1", "--dt", "0.01", "--projection", "orthographic",
                        "--eye", "0,0,10", "--look-at", "0,0,0", "--up", "0,1,0",
                        "--ortho-height", "0.5", "--width", "5", "--height", "5",
                        "--threads", "1", "--no-light", "--quiet", "-o", str(out)], check=True)
        got, _ = png_centre(out)
        want = np.array(cm(a, bytes=True)[:3], dtype=int)
        assert np.abs(got - want).max() <= 1, ("rbfrender", ours, k, got, want)
        img = region_scene(a).render(CAMERA, OPAQUE, 5, 5, dt=0.01, alpha_ext=1.0, threads=1,
                                     attribute_colormap=ours)
        py = rbfvol.to_srgb8(img)[2, 2, :3].astype(int)
        assert np.abs(got - py).max() <= 1, ("rbfrender against save_png", ours, k, got, py)


def test_srgb_transfer_closed_form():
    u = np.linspace(0.0, 1.0, 4001)
    v = np.concatenate([u * u * 0.02, u])  # dense near the linear segment's end
    dec = np.where(v <= 0.04045, v / 12.92, ((v + 0.055) / 1.055) ** 2.4)
    assert np.allclose(srgb_to_linear(v), dec, rtol=1e-12, atol=0)
    enc = np.where(v <= 0.0031308, 12.92 * v, 1.055 * v ** (1 / 2.4) - 0.055)
    got = rbfvol.to_srgb8(np.dstack([v, v, v, np.ones_like(v)])[None, 0])[..., 0].ravel()
    assert np.array_equal(got, np.rint(255 * enc).astype(np.uint8))
    codes = np.arange(256) / 255.0  # decode then encode returns every 8-bit code
    back = rbfvol.to_srgb8(np.dstack([srgb_to_linear(codes)] * 3 + [np.ones(256)]))
    assert np.array_equal(back[0, :, 0], np.arange(256))


# Jmol's CPK table (jmol.sourceforge.net/jscolors, "Atom Colors"), 8-bit [R,G,B]
JMOL = {"H": (255, 255, 255), "C": (144, 144, 144), "N": (48, 80, 248), "O": (255, 13, 13),
        "F": (144, 224, 80), "Na": (171, 92, 242), "Mg": (138, 255, 0), "P": (255, 128, 0),
        "S": (255, 255, 48), "Cl": (31, 240, 31), "K": (143, 64, 212), "Ca": (61, 255, 0),
        "Fe": (224, 102, 51), "Cu": (200, 128, 51), "Zn": (125, 128, 176), "Br": (166, 41, 41),
        "I": (148, 0, 148), "Au": (255, 209, 35)}


@pytest.mark.parametrize("symbol", sorted(JMOL))
def test_element_colour_renders_as_jmol(tmp_path, symbol):
    """element_color through constant_color, rendered opaque and saved: Jmol's 8 bits."""
    tf = rbfvol.constant_color(rbfvol.element_color(symbol), 0.0, 0.1, 1000.0, 1000.0)
    img = rbfvol.Scene(np.zeros((1, 3)), radii=1.0).render(CAMERA, tf, 5, 5, dt=0.01,
                                                           alpha_ext=1.0, threads=1)
    rbfvol.save_png(tmp_path / "e.png", img)
    got, _ = png_centre(tmp_path / "e.png")
    assert tuple(got) == JMOL[symbol], (symbol, got)
