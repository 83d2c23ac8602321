"""render()'s numeric keywords are checked by the library's parameter table
(lib/params/params.c), as rbfrender's options and scene files are: the same values
refused with the range the header documents, and the values the header calls
"off" (0) accepted. The ranges below are written from include/rbfvol.h, not read
from the table."""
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
