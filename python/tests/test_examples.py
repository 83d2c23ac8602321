"""The examples run and write the image they promise."""
import os
import subprocess
import sys

import numpy as np

from conftest import REPO


def test_protein_example_writes_a_png_of_the_protein(tmp_path):
    out = tmp_path / "protein.png"
    run = subprocess.run([sys.executable, str(REPO / "examples" / "python" / "protein.py"),
                          "--output", str(out), "--size", "200"],
                         capture_output=True, text=True, cwd=tmp_path)
    assert run.returncode == 0, run.stderr
    assert "3341 atoms" in run.stdout
    import matplotlib.image
    png = matplotlib.image.imread(out)  # read back by matplotlib's PNG reader
    assert png.shape[:2] == (200, 200)
    import rbfvol
    # the example's background as the PNG stores it (sRGB-encoded)
    bg = rbfvol.to_srgb8(np.zeros((1, 1, 4)), (0.02, 0.02, 0.03, 1.0))[0, 0, :3] / 255.0
    lit = np.abs(png[..., :3] - bg).max(axis=2) > 0.1
    assert 0.05 < lit.mean() < 0.9  # a protein-sized blob, not an empty or full frame
    # per-element colours: red (oxygen) and blue (nitrogen) pixels both appear
    r, g, b = png[..., 0], png[..., 1], png[..., 2]
    assert ((r > 0.5) & (g < 0.3) & (b < 0.3)).any()
    assert ((b > 0.5) & (r < 0.4)).any()
