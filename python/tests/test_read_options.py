"""read_file takes every format and read option rbfrender takes, with the same
meaning: the options are walked from rbfrender itself (the formats its --help
lists, the read options its saved scene files record under scene.read), and for
each one the particles read_file reads equal, bit for bit, the particles
rbfrender loads with that option (written by its --write-raw and read back)."""
import json
import os
import re
import subprocess

import numpy as np
import pytest

import rbfvol
from conftest import REPO, need

DATA = REPO / "tests" / "io" / "data"
# Both sides get the same modes, so that only the option under test differs
# (rbfrender's own defaults for files, e.g. HDF5 density or one field per
# element with balls, are choices of the tool, not read options).
BASE_CLI = ["--radius-mode", "constant", "--value-mode", "constant", "--field-mode", "one"]
BASE_KW = dict(radius_mode="constant", value_mode="constant", field_mode="one")


def mda_file(name):
    """A file of MDAnalysisTests (AMBER NetCDF, PSF topologies), when installed;
    "DIR/file" names a file in one of its folders (MMCIF/1BD2_short.cif.gz)."""
    try:
        import MDAnalysisTests.datafiles as files
    except ImportError:
        pytest.skip("MDAnalysisTests is not installed (python/setup_python.sh installs it)")
    folder, _, rest = name.partition("/")
    return os.path.join(getattr(files, folder), rest) if rest else getattr(files, name)


def rbfrender():
    p = os.environ.get("RBFRENDER", str(REPO / "build" / "tools" / "rbfrender"))
    need(os.access(p, os.X_OK), f"rbfrender not built at {p} (build the C tools, or set RBFRENDER)")
    return p


def rbfrender_formats():
    """The --format names rbfrender's --help lists."""
    text = subprocess.run([rbfrender(), "--help"], capture_output=True, text=True).stdout
    m = re.search(r"--format F\s+(.*?)\(docs/formats.md\)", text, re.S)
    assert m, "rbfrender --help has no --format line"
    words = re.sub(r"\(default:[^)]*\)", "", m.group(1)).replace("or one of", ",")
    return {w.strip() for w in words.split(",") if w.strip()}


def rbfrender_read_options(tmp_path):
    """The read options rbfrender records in a scene file (scene.read keys)."""
    scene = tmp_path / "saved.json"
    subprocess.run([rbfrender(), "--file", str(DATA / "si8.xyz"), "--width", "8", "--height", "8",
                    "--save-scene", str(scene), "-o", str(tmp_path / "saved.png")],
                   check=True, capture_output=True)
    return set(json.loads(scene.read_text())["scene"]["read"])


def same_particles(tmp_path, path, cli, kw):
    """read_file(path, **kw) against rbfrender --file path CLI --write-raw."""
    raw = tmp_path / "loaded.rbfp"
    run = subprocess.run([rbfrender(), "--file", str(path), *cli, "--write-raw", str(raw)],
                         capture_output=True, text=True)
    assert run.returncode == 0, f"rbfrender {cli}: {run.stderr}"
    got = rbfvol.read_file(path, **kw)._state.inputs
    want = rbfvol.read_file(raw, format="raw")._state.inputs
    np.testing.assert_array_equal(np.asarray(got["positions"], np.float32), want["positions"])
    for key in ("radii", "values"):
        a, b = got[key], want[key]
        if isinstance(a, float) or isinstance(b, float):  # a constant on one side
            n = len(want["positions"])
            a, b = np.broadcast_to(np.float32(a), (n,)), np.broadcast_to(np.float32(b), (n,))
        np.testing.assert_array_equal(a, b, err_msg=f"{key} with {cli}")
    fa, fb = got["fields"], want["fields"]
    if fa is not None or fb is not None:
        n = len(want["positions"])
        np.testing.assert_array_equal(np.zeros(n) if fa is None else fa,
                                      np.zeros(n) if fb is None else fb, err_msg=f"fields {cli}")
    return got


# A sample file per format rbfrender takes.
FORMAT_FILES = {"xyz": "si8.xyz", "pdb": "charmm_adk.pdb", "lammps": "si8.lammpstrj",
                "hdf5": "snap_gadget.hdf5", "npy": "points16.npy", "gro": "water_ase.gro",
                "lammps-data": "si8_ase.data", "dcd": "cell_mda.dcd", "poscar": "POSCAR_nacl",
                "xdatcar": "XDATCAR_mgo", "trr": "box_mda.trr", "xtc": "water_mda.xtc",
                "raw": None, "auto": "si8.xyz", "netcdf": "mda:NCDF",
                "mmcif": "mda:MMCIF/1BD2_short.cif.gz"}


def test_every_format_rbfrender_takes(tmp_path):
    formats = rbfrender_formats()
    assert {"auto", "raw", "xyz", "xtc"} <= formats
    missing = formats - set(FORMAT_FILES)
    assert not missing, f"rbfrender reads formats this test has no file for: {missing}"
    raw = tmp_path / "cloud.rbfp"
    rng = np.random.default_rng(3)
    rbfvol.write_rbfp(raw, rng.random((50, 3)).astype(np.float32),
                      radii=(0.05 + 0.01 * rng.random(50)).astype(np.float32),
                      values=rng.random(50).astype(np.float32),
                      fields=(np.arange(50) % 3).astype(np.uint32), num_fields=3)
    for fmt in sorted(formats):
        name = FORMAT_FILES[fmt]
        path = (raw if name is None else mda_file(name[4:]) if name.startswith("mda:")
                else DATA / name)
        cli, kw = ["--format", fmt], dict(format=fmt)
        if fmt != "raw":  # raw files carry their own radii, values and fields
            cli, kw = cli + BASE_CLI, dict(kw, **BASE_KW)
        s = same_particles(tmp_path, path, cli, kw)
        assert len(s["positions"]) > 0, fmt


def _side_files(tmp_path):
    radii = tmp_path / "radii16.npy"
    np.save(radii, (0.1 + np.arange(16) / 100).astype(np.float32))
    odd = tmp_path / "odd.xyz"
    odd.write_text("2\n\nSi 0 0 0\nQq 1 1 1\n")
    return radii, odd


def read_option_cases(tmp_path):
    """Per scene.read key: (file, rbfrender options, read_file keywords) cases."""
    radii, odd = _side_files(tmp_path)
    mq, si, adk = DATA / "mass_q_elem.lammpstrj", DATA / "si8.xyz", DATA / "charmm_adk.pdb"
    pts = DATA / "points16.npy"
    return {
        "radius_mode": [(si, ["--radius-mode", m, "--field-mode", "one"],
                         dict(radius_mode=m)) for m in ("auto", "covalent", "vdw", "constant")]
        + [(DATA / "snap_gadget.hdf5", ["--radius-mode", "smoothing", "--value-mode", "constant"],
            dict(radius_mode="smoothing"))],
        "radius": [(si, ["--radius-mode", "constant", "--radius", "0.7", "--field-mode", "one"],
                    dict(radius_mode="constant", radius=0.7))],
        "radius_scale": [(si, ["--radius-scale", "1.5", "--field-mode", "one"],
                          dict(radius_scale=1.5))],
        "radius_column": [(mq, ["--radius-column", "mass", "--field-mode", "one"],
                           dict(radius_column="mass"))],
        "value_mode": [(mq, ["--value-mode", "mass", "--field-mode", "one"],
                        dict(value_mode="mass")),
                       (DATA / "snap_gadget.hdf5", ["--value-mode", "density"],
                        dict(value_mode="density"))],
        "value_column": [(mq, ["--value-column", "q", "--field-mode", "one"],
                          dict(value_column="q"))],
        "field_mode": [(adk, ["--field-mode", "element"], dict(field_mode="element")),
                       (DATA / "si8.lammpstrj", ["--field-mode", "type"], dict(field_mode="type"))],
        "frame": [(DATA / "traj.extxyz", ["--frame", "1", "--field-mode", "one"], dict(frame=1))],
        "part_type": [(DATA / "snap_gadget.hdf5", ["--part-type", "1", "--value-mode", "constant"],
                       dict(hdf5_part_type=1))],
        "unknown_element_ok": [(odd, ["--unknown-element-ok", "--field-mode", "one"],
                                dict(unknown_element_ok=True))],
        "npy_values": [(pts, ["--npy-values", str(DATA / "values16.npy")],
                        dict(npy_values=str(DATA / "values16.npy")))],
        "npy_radii": [(pts, ["--npy-radii", str(radii)], dict(npy_radii=str(radii)))],
        "npy_fields": [(pts, ["--npy-fields", str(DATA / "fields16_i4.npy")],
                        dict(npy_fields=str(DATA / "fields16_i4.npy")))],
        "select": [(adk, ["--select", "name CA", "--field-mode", "one"], dict(select="name CA"))],
        "topology": [(mda_file("DCD"), ["--topology", mda_file("PSF"), "--field-mode", "element"],
                      dict(topology=mda_file("PSF"), field_mode="element"))],
        "keep_virtual_sites": [(DATA / "select_tip4p.gro.gz", ["--keep-virtual-sites",
                                                               "--field-mode", "one"],
                                dict(keep_virtual_sites=True))],
        "wrap": [(DATA / "si8.extxyz", ["--wrap", "--field-mode", "one"], dict(wrap=True))],
        "replicate": [(DATA / "si8.lammpstrj", ["--replicate", "2,1,3", "--field-mode", "type"],
                       dict(replicate=(2, 1, 3), field_mode="type"))],
    }


def test_every_read_option_rbfrender_takes(tmp_path):
    options = rbfrender_read_options(tmp_path)
    cases = read_option_cases(tmp_path)
    missing = options - set(cases)
    assert not missing, f"rbfrender takes read options read_file is not checked for: {missing}"
    for key in sorted(options):
        for path, cli, kw in cases[key]:
            same_particles(tmp_path, path, cli, kw)
    # an implied mode is the one rbfrender implies, and an explicit one wins
    s = rbfvol.read_file(DATA / "mass_q_elem.lammpstrj", value_column="q")
    assert not isinstance(s._state.inputs["values"], float)
    s = rbfvol.read_file(DATA / "mass_q_elem.lammpstrj", value_column="q", value_mode="constant")
    assert isinstance(s._state.inputs["values"], float)


def test_raw_round_trip_and_refusal(tmp_path):
    """What write_rbfp writes, read_file reads back exactly; a cut file is refused."""
    raw = tmp_path / "p.rbfp"
    xyz = np.arange(30, dtype=np.float32).reshape(10, 3)
    rbfvol.write_rbfp(raw, xyz, radii=0.25, values=np.linspace(-1, 1, 10, dtype=np.float32))
    s = rbfvol.read_file(raw)
    np.testing.assert_array_equal(s._state.inputs["positions"], xyz)
    assert s._state.inputs["radii"] == 0.25
    np.testing.assert_array_equal(s._state.inputs["values"], np.linspace(-1, 1, 10, dtype=np.float32))
    raw.write_bytes(raw.read_bytes()[:-1])
    with pytest.raises(rbfvol.RbfError, match="truncated"):
        rbfvol.read_file(raw)
