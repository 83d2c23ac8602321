"""render()'s numeric keywords are checked by the library's parameter table
(lib/params/params.c), as rbfrender's options and scene files are: the same values
refused with the range the header documents, and the values the header calls
"off" (0) accepted. The ranges below are written from include/rbfvol.h, not read
from the table; the conformance walk at the end reads the table (rbf_param_at) and
checks that every row reaches Python with its key, default and range."""
import numpy as np
import pytest

import rbfvol


@pytest.fixture(scope="module")
def scene():
    rng = np.random.default_rng(7)
    return rbfvol.Scene(rng.random((300, 3)).astype("f4"), radii=0.05)


REFUSED = [  # keyword, value, the documented range as the message gives it
    ("sigma", 2000.0, "(0, 1000]"),
    ("sigma", 0.0, "(0, 1000]"),
    ("dt", -1.0, "finite and > 0"),
    ("kappa", 1e39, "finite and > 0"),
    ("alpha_ext", 0.0, "(0, 1]"),
    ("buffer_len", 4097, "[1, 4096]"),
    ("tile_size", 0, "[1, 4096]"),
    ("threads", 1025, "[0, 1024]"),
    ("target_error", 9e-7, "[1e-06, 1]"),
    ("adaptive_steps", 0.5, "[1, 10000]"),
    ("amplitude_tolerance", 1.0, "(0, 1)"),
]


@pytest.mark.parametrize("key,value,range_text", REFUSED)
def test_out_of_range_refused_with_the_table_range(scene, key, value, range_text):
    with pytest.raises(Exception) as e:
        scene.render(width=8, height=8, **{key: value})
    assert key in str(e.value) and range_text in str(e.value), str(e.value)


@pytest.mark.parametrize("key,value", [("target_error", 0.0), ("adaptive_steps", 0.0),
                                       ("amplitude_tolerance", 0.0), ("sphere_scale", 0.0),
                                       ("target_error", 1e-6), ("sigma", 1000.0),
                                       ("buffer_len", 4096), ("threads", 0)])
def test_edges_and_off_accepted(scene, key, value):
    image = scene.render(width=8, height=8, **{key: value})
    assert np.asarray(image).shape[:2] == (8, 8)


# ---- conformance: every row of the library's table, walked from the table itself
ROWS = rbfvol._core.param_table()
LOCAL_DEFAULTS = {"dt"}  # Python's own default: half the median radius (docs/python.md)
POSITIONAL = {"width", "height"}


def _python_value(row, v):
    """The keyword value Python takes for a row's number v."""
    t = row["type"]
    if t == "enum":
        return row["names"][int(v)]
    if t == "bool":
        return bool(v)
    if t == "int" or t == "mask":
        return int(v)
    if t == "float3":
        return (float(v),) * 3
    return float(v)


def _outside(row):
    """Values just outside the row's range (none where the range is open-ended)."""
    t, lo, hi = row["type"], row["min"], row["max"]
    if t not in ("int", "float"):
        return []
    step = 1 if t == "int" else max(abs(lo), 1.0) * 1e-3
    out = []
    below = lo if row["min_exclusive"] else lo - step
    if not (row["zero_is_off"] and below == 0.0) and np.isfinite(below):
        out.append(below)
    if np.isfinite(hi):
        out.append(hi if row["max_exclusive"] else hi + max(step, abs(hi) * 1e-3 if t == "float" else 1))
    return out


def test_table_is_the_one_documented():
    keys = [r["key"] for r in ROWS]
    assert len(keys) == len(set(keys)) and {"sigma", "dt", "kappa", "leaf_size"} <= set(keys)


@pytest.mark.parametrize("row", [r for r in ROWS if r["volume"] and r["key"] not in
                                 POSITIONAL | LOCAL_DEFAULTS], ids=lambda r: r["key"])
def test_every_render_row_is_a_keyword_with_the_table_default(scene, row):
    # the row's key is a render() keyword, and its table default renders the
    # image of render() without it
    want = np.asarray(scene.render(width=12, height=10))
    got = np.asarray(scene.render(width=12, height=10,
                                  **{row["key"]: _python_value(row, row["default"])}))
    assert np.array_equal(got, want), row["key"]


@pytest.mark.parametrize("row", [r for r in ROWS if (r["volume"] or r["projection"]) and
                                 r["key"] not in POSITIONAL and _outside(r)],
                         ids=lambda r: r["key"])
def test_every_row_refuses_outside_its_range_naming_it(scene, row):
    for v in _outside(row):
        with pytest.raises(Exception) as e:
            scene.render(width=8, height=8, lighting=True, **{row["key"]: _python_value(row, v)})
        assert row["key"] in str(e.value), (row["key"], v, str(e.value))


@pytest.mark.parametrize("row", [r for r in ROWS if r["type"] == "enum" and r["volume"]],
                         ids=lambda r: r["key"])
def test_every_enum_name_is_taken_and_others_refused(scene, row):
    for name in row["names"]:
        if row["key"] == "isa" and name not in ("auto", "scalar") and \
                not rbfvol._core.isa_supported(name):
            continue  # a backend this CPU lacks is refused by the library, rightly
        scene.render(width=8, height=8, **{row["key"]: name})
    with pytest.raises(Exception, match="no-such"):
        scene.render(width=8, height=8, **{row["key"]: "no-such"})


def test_scene_rows_are_scene_keywords():
    rng = np.random.default_rng(3)
    xyz = rng.random((400, 3))
    base = rbfvol.Scene(xyz, radii=0.05).info()
    rows = {r["key"]: r for r in ROWS if r["scene"]}
    assert set(rows) == {"bvh_quality", "leaf_size"}
    q = rows["bvh_quality"]
    same = rbfvol.Scene(xyz, radii=0.05, bvh_quality=q["names"][int(q["default"])],
                        leaf_size=int(rows["leaf_size"]["default"])).info()
    assert (same["bvh_nodes"], same["bvh_leaves"]) == (base["bvh_nodes"], base["bvh_leaves"])
    with pytest.raises(Exception, match="leaf_size"):
        rbfvol.Scene(xyz, radii=0.05, leaf_size=int(rows["leaf_size"]["max"]) + 1)
