"""Scenes from MDAnalysis, ASE and HDF5 snapshots, checked against the C
library's own readers of the same files (rbfvol_io) and its element tables."""
import numpy as np
import pytest

import rbfvol
from rbfvol import _core


def test_element_tables():
    assert rbfvol.atomic_number("C") == 6 and rbfvol.atomic_number("si") == 14
    assert rbfvol.element_symbol(8) == "O"
    assert rbfvol.element_radius("C") == pytest.approx(0.76, abs=1e-6)  # Cordero 2008
    assert rbfvol.element_radius("C", "vdw") == pytest.approx(1.70, abs=1e-6)  # Bondi 1964
    with pytest.raises(ValueError):
        rbfvol.element_radius("Xx")


def test_mdanalysis_universe_matches_the_library_pdb_reader(tmp_path):
    """MDAnalysis guesses the elements (its own guesser) and writes a PDB with an
    element column; rbfvol_io's PDB reader of that file gives the same scene."""
    MDAnalysis = pytest.importorskip("MDAnalysis")
    from MDAnalysisTests.datafiles import PDB_small
    u = MDAnalysis.Universe(PDB_small)
    u.guess_TopologyAttrs(to_guess=["elements"])
    path = str(tmp_path / "adk.pdb")
    u.atoms.write(path)
    scene = rbfvol.from_mdanalysis(u)
    c = _core.read_particles(path, {"radius_mode": 1, "field_mode": 1})
    assert scene.num_particles == len(c["positions"]) == u.atoms.n_atoms == 3341
    assert scene.field_names == c["field_names"] == ["H", "C", "N", "O", "S"]
    assert np.allclose(u.atoms.positions, c["positions"], atol=1e-3)
    c_scene = rbfvol.Scene(c["positions"], c["radii"], c["values"], c["fields"],
                           num_fields=c["num_fields"])
    a = scene.render(width=32, height=32, threads=1)
    assert a[..., 3].max() > 0.1
    assert np.abs(a - c_scene.render(width=32, height=32, threads=1)).max() < 1e-3


def test_mdanalysis_without_elements_guesses_them_from_names():
    """adk_open.pdb has no element column: the helper's name-based guess (first
    letter, then two) agrees with MDAnalysis' own element guesser."""
    MDAnalysis = pytest.importorskip("MDAnalysis")
    from MDAnalysisTests.datafiles import PDB_small
    u = MDAnalysis.Universe(PDB_small)
    ours = rbfvol.from_mdanalysis(u)
    u.guess_TopologyAttrs(to_guess=["elements"])
    theirs = rbfvol.from_mdanalysis(u)
    assert ours.field_names == theirs.field_names
    assert np.array_equal(ours.render(width=24, height=24, threads=1),
                          theirs.render(width=24, height=24, threads=1))


def test_mdanalysis_atomgroup_and_vdw_radii():
    MDAnalysis = pytest.importorskip("MDAnalysis")
    from MDAnalysisTests.datafiles import PDB_small
    ca = MDAnalysis.Universe(PDB_small).select_atoms("name CA")
    s = rbfvol.from_mdanalysis(ca, radius="vdw")
    assert s.num_particles == ca.n_atoms and s.field_names == ["C"]
    assert s.info()["max_radius"] == pytest.approx(1.70)


def test_ase_atoms():
    ase = pytest.importorskip("ase")
    from ase.build import molecule
    water = molecule("H2O")
    s = rbfvol.from_ase(water)
    assert s.field_names == ["H", "O"] and s.num_particles == 3
    assert s.info()["max_radius"] == pytest.approx(rbfvol.element_radius("O"))
    s1 = rbfvol.from_ase(water, radius=0.5, by_element=False)
    assert s1.num_fields == 1 and s1.info()["max_radius"] == pytest.approx(0.5)


def _snapshot(tmp_path, code, density=True):
    h5py = pytest.importorskip("h5py")
    rng = np.random.default_rng(11)
    n = 500
    path = tmp_path / f"{code}.hdf5"
    with h5py.File(path, "w") as f:
        hdr = f.create_group("Header")
        hdr.attrs["NumPart_ThisFile"] = np.array([n, 0, 0, 0, 0, 0], dtype=np.uint32)
        hdr.attrs["NumPart_Total"] = np.array([n, 0, 0, 0, 0, 0], dtype=np.uint32)
        hdr.attrs["MassTable"] = np.zeros(6)
        if code == "swift":
            f.create_group("HydroScheme")
        g = f.create_group("PartType0")
        g["Coordinates"] = rng.random((n, 3)) * 10.0
        g["SmoothingLength"] = 0.3 + 0.2 * rng.random(n)
        g["Masses"] = 1.0 + rng.random(n)
        g["InternalEnergy"] = 5.0 + rng.random(n)
        if density:
            g["Density"] = 0.5 + 3.0 * rng.random(n)
    return path


# value modes as rbfrender's --value-mode, each against rbfvol_io's own HDF5 reader
_C_VALUE_MODES = {"constant": 0, "column": 1, "mass": 2, "density": 3, "mass-density": 4}


@pytest.mark.parametrize("code", ["gadget", "swift"])
@pytest.mark.parametrize("mode", ["constant", "column", "mass", "density", "mass-density"])
def test_hdf5_snapshot_matches_the_library_hdf5_reader(tmp_path, code, mode):
    h5py = pytest.importorskip("h5py")
    path = _snapshot(tmp_path, code)
    kw = {"value_column": "InternalEnergy"} if mode == "column" else {}
    s = rbfvol.from_hdf5(str(path), value_mode=mode, **kw)
    opts = {"radius_mode": 5, "value_mode": _C_VALUE_MODES[mode]}
    if mode == "column":
        opts["value_column"] = "InternalEnergy"
    c = _core.read_particles(str(path), opts)
    factor = _core.SMOOTHING_FACTOR_SWIFT if code == "swift" else _core.SMOOTHING_FACTOR_GADGET
    with h5py.File(path) as f:
        h = f["PartType0/SmoothingLength"][...]
    assert np.allclose(c["radii"], h * factor, rtol=1e-6)
    cs = rbfvol.Scene(c["positions"], c["radii"], c["values"])
    a = s.render(width=24, height=24, threads=1)
    b = cs.render(width=24, height=24, threads=1)
    assert a[..., 3].max() > 0.01
    assert np.abs(a - b).max() < 1e-4 * max(1.0, float(np.abs(b).max()))


@pytest.mark.parametrize("density", [True, False])
def test_hdf5_default_is_rbfrenders(tmp_path, density):
    """No value_mode: Density when the snapshot has it, else the constant 1 (rbfrender's default)."""
    path = _snapshot(tmp_path, "gadget", density=density)
    want = rbfvol.from_hdf5(str(path), value_mode="density" if density else "constant")
    got = rbfvol.from_hdf5(str(path))
    assert np.array_equal(got.render(width=16, height=16, threads=1),
                          want.render(width=16, height=16, threads=1))


def test_hdf5_old_value_keyword_still_names_the_mode(tmp_path):
    path = _snapshot(tmp_path, "gadget")
    for mode in ("mass", "density", "mass-density"):
        old = rbfvol.from_hdf5(str(path), value=mode)
        new = rbfvol.from_hdf5(str(path), value_mode=mode)
        assert np.array_equal(old.render(width=16, height=16, threads=1),
                              new.render(width=16, height=16, threads=1)), mode
    # value is the constant (default 1): default_range() spans 0 ... max |value|
    assert rbfvol.from_hdf5(str(path), value_mode="constant", value=2.0).default_range()[1] == 2.0
    assert rbfvol.from_hdf5(str(path), value_mode="constant").default_range()[1] == 1.0


@pytest.mark.parametrize("kw, exc, words", [
    ({"value_mode": "masses"}, ValueError, ["value_mode", "mass-density"]),
    ({"value_mode": "column"}, TypeError, ["value_column"]),
    ({"value": [1.0]}, TypeError, ["value"]),
    ({"value": "mass", "value_mode": "density"}, ValueError, ["value", "value_mode"]),
])
def test_hdf5_bad_value_arguments_are_named(tmp_path, kw, exc, words):
    path = _snapshot(tmp_path, "gadget")
    with pytest.raises(exc) as e:
        rbfvol.from_hdf5(str(path), **kw)
    for w in words:
        assert w in str(e.value)


def test_read_file_and_reader_errors(tmp_path):
    p = tmp_path / "two.xyz"
    p.write_text("2\ncomment\nC 0 0 0\nO 1.2 0 0\n")
    s = rbfvol.read_file(p, field_mode="element")
    assert s.num_particles == 2 and s.field_names == ["C", "O"]
    bad = tmp_path / "bad.xyz"
    bad.write_text("2\ncomment\nC 0 0 0\nO 1.2 zz 0\n")
    with pytest.raises(rbfvol.RbfError) as e:
        rbfvol.read_file(bad)
    assert "bad.xyz:4" in str(e.value)  # the reader's file:line message


def test_read_file_gro_matches_mdanalysis():
    """GROMACS .gro by rbfvol_io (format="gro"; nm converted to angstrom) against
    MDAnalysis' own GRO reader of the same file (MDAnalysisTests): positions,
    atom count, and the velocity column kept as the attribute. The file is TIP4P
    water: its virtual sites MW are dropped unless kept (docs/formats.md)."""
    MDAnalysis = pytest.importorskip("MDAnalysis")
    from MDAnalysisTests.datafiles import GRO, GRO_velocity
    u = MDAnalysis.Universe(GRO)
    s = rbfvol.read_file(GRO, format="gro", radius=1.0, radius_mode="constant",
                         keep_virtual_sites=True)
    assert s.num_particles == u.atoms.n_atoms == 47681
    assert np.allclose(s._state.inputs["positions"], u.atoms.positions, atol=1e-3)
    real = u.select_atoms("not name MW")
    s = rbfvol.read_file(GRO, format="gro", radius=1.0, radius_mode="constant")
    assert s.num_particles == real.n_atoms == 47681 - 11084
    assert np.allclose(s._state.inputs["positions"], real.positions, atol=1e-3)
    uv = MDAnalysis.Universe(GRO_velocity)
    sv = rbfvol.read_file(GRO_velocity, format="gro", radius=1.0, radius_mode="constant",
                          attribute_column="vx")
    # MDAnalysis gives angstrom/ps; the file (and the attribute) holds nm/ps
    assert np.allclose(sv._state.inputs["attribute"] * 10.0, uv.atoms.velocities[:, 0], atol=1e-3)
    assert sv._state.attribute_range == pytest.approx(
        (uv.atoms.velocities[:, 0].min() / 10, uv.atoms.velocities[:, 0].max() / 10), abs=1e-4)
    img = sv.render(width=16, height=16, threads=1, attribute_colormap="viridis")
    assert img[..., 3].max() > 0.05


def test_read_file_lammps_data_matches_mdanalysis():
    """A LAMMPS data file (format="lammps-data") against MDAnalysis' DATA reader:
    positions, one field per atom type, and the molecule-id and charge columns
    kept as the attribute."""
    MDAnalysis = pytest.importorskip("MDAnalysis")
    from MDAnalysisTests.datafiles import LAMMPSdata
    u = MDAnalysis.Universe(LAMMPSdata)
    s = rbfvol.read_file(LAMMPSdata, format="lammps-data", field_mode="type",
                         radius_mode="constant", radius=1.0, attribute_column="mol")
    assert s.num_particles == u.atoms.n_atoms == 18364
    order = np.argsort(u.atoms.ids)  # the file's order, by atom id
    assert np.allclose(s._state.inputs["positions"], u.atoms.positions[order], atol=1e-3)
    types = u.atoms.types[order].astype(int)
    assert s.num_fields == len(np.unique(types))
    assert np.array_equal(np.unique(types)[s._state.inputs["fields"]], types)
    assert np.array_equal(s._state.inputs["attribute"], u.atoms.resids[order].astype(np.float32))
    q = rbfvol.read_file(LAMMPSdata, format="lammps-data", radius_mode="constant",
                         attribute_column="q")
    assert np.allclose(q._state.inputs["attribute"], u.atoms.charges[order], atol=1e-6)
