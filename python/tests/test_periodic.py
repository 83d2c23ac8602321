"""read_file's wrap and replicate keywords against ASE on a file ASE writes (a
triclinic cell, atoms up to 1.5 cells outside it): atoms.wrap() and
atoms.repeat() positions, in ASE's order, within float rounding; a file without
a cell raises RbfError naming the keyword."""
import numpy as np
import pytest

import rbfvol

ase = pytest.importorskip("ase")
import ase.io  # noqa: E402


def ase_file(tmp_path):
    rng = np.random.default_rng(11)
    cell = ase.geometry.cellpar_to_cell([8.0, 9.0, 10.0, 75.0, 85.0, 105.0])
    atoms = ase.Atoms(symbols=["O", "H", "C"] * 10, positions=rng.uniform(-1.5, 2.5, (30, 3)) @ cell,
                      cell=cell, pbc=True)
    path = tmp_path / "cell.extxyz"
    ase.io.write(path, atoms, format="extxyz")
    return path, ase.io.read(path)


def positions(scene):
    return np.asarray(scene._state.inputs["positions"], dtype=np.float64)


def test_wrap_and_repeat_as_ase(tmp_path):
    path, atoms = ase_file(tmp_path)
    wrapped = atoms.copy()
    wrapped.wrap()
    np.testing.assert_allclose(positions(rbfvol.read_file(path, wrap=True)), wrapped.positions,
                               atol=2e-5)
    np.testing.assert_allclose(positions(rbfvol.read_file(path, replicate=(2, 2, 1))),
                               atoms.repeat((2, 2, 1)).positions, atol=2e-5)
    both = wrapped.repeat((1, 3, 2))
    np.testing.assert_allclose(positions(rbfvol.read_file(path, wrap=True, replicate=(1, 3, 2))),
                               both.positions, atol=2e-5)


def test_refusals_name_the_keyword(tmp_path):
    plain = tmp_path / "plain.xyz"
    plain.write_text("1\n\nC 0 0 0\n")
    with pytest.raises(rbfvol.RbfError, match="wrap"):
        rbfvol.read_file(plain, wrap=True)
    with pytest.raises(rbfvol.RbfError, match="replicate"):
        rbfvol.read_file(plain, replicate=(2, 1, 1))
    with pytest.raises(ValueError, match="replicate"):
        rbfvol.read_file(plain, replicate=(2, 0, 1))
