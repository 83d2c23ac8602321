"""A Scene owns its inputs (docs/python.md, "Copies and ownership"): changing the
caller's arrays after Scene(...) or update(...) changes nothing, neither the
image nor the colour range taken from the data, and cannot crash it (issue 26
N1: field ids changed to 17 after construction crashed the field sampler)."""
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import rbfvol
from rbfvol import _core


def _inputs():
    rng = np.random.default_rng(26)
    n = 2000
    return dict(positions=rng.random((n, 3)).astype(np.float32),
                radii=(0.03 + 0.03 * rng.random(n)).astype(np.float32),
                values=(0.5 + rng.random(n)).astype(np.float32),
                fields=(np.arange(n) % 2).astype(np.uint32),
                attribute=rng.random(n).astype(np.float32))


def _render(scene):
    # the default colour map spans auto_range(), sampled from the Scene's kept
    # arrays, so a change to them shows in the image; attribute colouring reads
    # the attribute; a projection reads the C scene
    img = scene.render(width=40, height=32, threads=1)
    proj = scene.render_projection(width=24, height=20, threads=1)
    if scene._state.inputs["attribute"] is None:
        return img, proj
    att = scene.render(width=40, height=32, threads=1, attribute_colormap="viridis")
    return img, proj, att


def _mutate(a):
    if a.dtype.kind == "u":
        a[:] = 17  # beyond the 16 fields the sampler's per-field sums hold
    else:
        a *= 3.0
        a[::7] = np.nan


@pytest.mark.parametrize("where", ["constructor", "update"])
def test_changing_every_input_after_the_call_changes_nothing(where):
    pristine = _inputs()
    expected = _render(rbfvol.Scene(**{k: v.copy() for k, v in pristine.items()}))
    given = {k: v.copy() for k, v in pristine.items()}
    if where == "constructor":
        s = rbfvol.Scene(**given)
    else:
        s = rbfvol.Scene(pristine["positions"].copy() + 5.0)
        s.update(**given)
    for a in given.values():
        _mutate(a)
    got = _render(s)
    assert len(expected) == len(got) == 3
    for e, g in zip(expected, got):
        assert np.array_equal(e, g)


def test_float64_and_strided_inputs_are_owned_too():
    p = _inputs()
    pos64 = p["positions"].astype(np.float64)
    wide = np.zeros((2 * len(pos64), 3))
    wide[::2] = pos64
    expected = _render(rbfvol.Scene(pos64.copy(), radii=p["radii"].astype(np.float64)))
    r64 = p["radii"].astype(np.float64)
    s = rbfvol.Scene(pos64, radii=r64)
    pos64 *= 2.0
    r64 *= 5.0
    assert all(np.array_equal(a, b) for a, b in zip(expected, _render(s)))
    s2 = rbfvol.Scene(wide[::2], radii=p["radii"].astype(np.float64))
    wide[:] = -1.0
    assert all(np.array_equal(a, b) for a, b in zip(expected, _render(s2)))


def test_issue_repro_does_not_crash():
    # the reproduction of issue 26 N1 in a fresh interpreter (a crash there is a
    # failed test, not a crashed test run)
    code = textwrap.dedent("""
        import numpy as np, rbfvol
        x = np.random.default_rng(1).random((2000, 3)).astype('f4')
        ids = (np.arange(2000) % 2).astype('u4')
        s = rbfvol.Scene(x, radii=0.05, fields=ids)
        ref = rbfvol.Scene(x.copy(), radii=0.05, fields=ids.copy()).render(width=32, height=32)
        ids[:] = 17
        img = s.render(width=32, height=32)
        assert np.array_equal(img, ref)
        print("ok")
    """)
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0 and r.stdout.strip() == "ok", (r.returncode, r.stderr[-2000:])


def test_field_sampler_refuses_ids_beyond_num_fields():
    # the C sampler checks every id where it reads them (lib/io/field_sample.c)
    x = np.random.default_rng(2).random((50, 3)).astype(np.float32)
    ids = np.zeros(50, dtype=np.uint32)
    ids[10] = 17
    args = (x, None, 0.05, None, 1.0, ids, 2, [0.5, 0.5, 3.0], [0.5, 0.5, 0.5], [0.0, 1.0, 0.0],
            _core.PERSPECTIVE, 45.0, 1.0, 32, 32, 2.0, 1.0, False)
    with pytest.raises(ValueError, match=r"fields\[10\] = 17"):
        _core.auto_classify(*args)
    ids[10] = 1
    assert _core.auto_classify(*args) is not None


def test_kept_arrays_are_read_only_copies():
    p = _inputs()
    s = rbfvol.Scene(**p)
    for key in ("positions", "radii", "values", "fields", "attribute"):
        kept = s._state.inputs[key]
        assert not np.may_share_memory(kept, p[key]), key
        assert not kept.flags.writeable, key
