"""read_file(select=...) keeps exactly the atoms MDAnalysis' select_atoms picks
(tests/io/data/selections.truth, written by make_selections.py with MDAnalysis from
the same committed files), with their own positions, and a malformed selection
raises RbfError naming the position and the token."""
import os

import numpy as np
import pytest

import rbfvol

DATA = os.path.join(os.path.dirname(__file__), "..", "..", "tests", "io", "data")


def truth():
    """[(file, selection, indices)] of selections.truth."""
    out, name, sel = [], None, None
    with open(os.path.join(DATA, "selections.truth")) as f:
        for line in f:
            w = line.rstrip("\n")
            if w.startswith("file "):
                name = w.split()[1]
            elif w.startswith("select "):
                sel = w[len("select "):]
            elif w.startswith("indices "):
                ix = []
                for run in w.split()[1:]:
                    a, _, b = run.partition("-")
                    ix.extend(range(int(a), int(b or a) + 1))
                out.append((name, sel, np.array(ix)))
    return out


CASES = truth()


def positions(scene):
    return np.asarray(scene._state.inputs["positions"], dtype=np.float64)


# 4E43 has skipped alternate locations, so its rows are not its file indices.
@pytest.mark.parametrize("name,sel,ix", [c for c in CASES if "4e43" not in c[0]],
                         ids=[f"{c[0]}:{c[1]}" for c in CASES if "4e43" not in c[0]])
def test_selected_atoms_equal_mdanalysis(name, sel, ix):
    path = os.path.join(DATA, name)
    everything = positions(rbfvol.read_file(path, keep_virtual_sites=True))
    chosen = positions(rbfvol.read_file(path, keep_virtual_sites=True, select=sel))
    assert chosen.shape == (len(ix), 3)
    assert np.array_equal(chosen, everything[ix])


def test_counts_with_alternate_locations():
    for name, sel, ix in CASES:
        if "4e43" in name:
            s = rbfvol.read_file(os.path.join(DATA, name), select=sel)
            assert positions(s).shape[0] == len(ix), sel


def test_errors_name_position_and_token():
    path = os.path.join(DATA, "select_adk.pdb.gz")
    with pytest.raises(rbfvol.RbfError, match=r"at character 13, 'foo': unknown keyword"):
        rbfvol.read_file(path, select="name CA and foo 3")
    with pytest.raises(rbfvol.RbfError, match=r"'\)' expected to close the '\(' at character 1"):
        rbfvol.read_file(path, select="(name CA")
    with pytest.raises(rbfvol.RbfError, match=r"selects none of the 676 particles"):
        rbfvol.read_file(path, select="resname XYZ")
    with pytest.raises(TypeError, match="select"):
        rbfvol.read_file(path, select=3)
