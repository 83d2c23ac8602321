"""read_file reads DCD, TRR, XTC and VASP files as the C readers do: every
coordinate of several frames equal to what MDAnalysis / ASE read from the same
files (tests/io/data/*.truth, written by those tools through the make_*.py
scripts beside them), and the format names map to rbfvol_io's enum."""
import os

import numpy as np
import pytest

import rbfvol
from rbfvol import _core
from rbfvol.sources import _FORMATS

DATA = os.path.join(os.path.dirname(__file__), "..", "..", "tests", "io", "data")


def truth_frames(truth, name):
    """{frame: (N, 3) positions} of file `name` in a .truth file."""
    frames, cur, want = {}, None, False
    with open(os.path.join(DATA, truth)) as f:
        for line in f:
            w = line.split()
            if not w:
                continue
            if w[0] == "file":
                want = w[1] == name
                cur = None
            elif w[0] == "frame" and want:
                cur = frames.setdefault(int(w[1]), [])
            elif cur is not None and want and len(w) >= 3:
                cur.append([float(x) for x in w[:3]])
    return {k: np.array(v) for k, v in frames.items()}


@pytest.mark.parametrize("truth,name,fmt", [("xtc.truth", "water_mda.xtc", "xtc"),
                                            ("trr.truth", "box_mda.trr", "trr"),
                                            ("dcd.truth", "cell_mda.dcd", "dcd"),
                                            ("vasp.truth", "POSCAR_nacl", "poscar")])
def test_positions_equal_the_other_tools(truth, name, fmt):
    frames = truth_frames(truth, name)
    assert frames, f"no frames of {name} in {truth}"
    for k, want in frames.items():
        for given in ("auto", fmt):
            d = _core.read_particles(os.path.join(DATA, name),
                                     {"format": _FORMATS[given], "frame": k, "radius_mode": 3,
                                      "radius": 1.0})
            got = np.asarray(d["positions"], dtype=np.float64).reshape(-1, 3)
            np.testing.assert_allclose(got, want, rtol=2e-6, atol=2e-5,
                                       err_msg=f"{name} frame {k} format {given}")


def test_read_file_takes_the_new_names():
    s = rbfvol.read_file(os.path.join(DATA, "water_mda.xtc"), format="xtc", radius_mode="constant",
                         radius=1.0, frame=3)
    assert s.info()["num_particles"] == 120


def test_topology_names_a_dcd_as_mdanalysis_does():
    """read_file(dcd, topology=psf): elements, selections and positions of the
    alpha carbons of MDAnalysisTests' adenylate kinase, as MDAnalysis reads them."""
    mda = pytest.importorskip("MDAnalysis")
    tests = pytest.importorskip("MDAnalysisTests.datafiles")
    u = mda.Universe(tests.PSF, tests.DCD)
    ca = u.select_atoms("protein and name CA")
    u.trajectory[5]
    rbfvol.read_file(tests.DCD, topology=tests.PSF, frame=5, field_mode="element",
                     select="protein and name CA")  # the keyword reaches the reader
    d = _core.read_particles(tests.DCD, {"topology": tests.PSF, "frame": 5, "field_mode": 1,
                                         "select": "protein and name CA"})
    assert len(d["positions"]) == len(ca) == 214
    np.testing.assert_allclose(d["positions"], ca.positions, atol=1e-4)
    assert list(d["field_names"]) == ["H", "C", "N", "O", "S"]
    with pytest.raises(rbfvol.RbfError, match="adk_dims.dcd has 3341"):
        rbfvol.read_file(tests.DCD, topology=tests.PRM)
