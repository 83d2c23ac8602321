"""Arrays in every accepted dtype and layout give the same scene; bad arrays raise."""
import numpy as np
import pytest

import rbfvol
from conftest import small_render


def layouts(a):
    """The same values as float32/float64, C order, Fortran order, and a strided view."""
    out = {}
    for dt in (np.float32, np.float64):
        c = np.ascontiguousarray(a, dtype=dt)
        out[f"{np.dtype(dt).name}-C"] = c
        out[f"{np.dtype(dt).name}-F"] = np.asfortranarray(c)
        wide = np.zeros((2 * a.shape[0],) + a.shape[1:], dtype=dt)
        wide[::2] = c
        out[f"{np.dtype(dt).name}-strided"] = wide[::2]
    return out


def test_every_dtype_and_layout_renders_the_same_image(cloud):
    xyz, radii, values = cloud
    base = small_render(rbfvol.Scene(xyz, radii, values))
    assert base[..., 3].max() > 0.1  # the scene is in view
    pos_l, rad_l, val_l = layouts(xyz), layouts(radii), layouts(values)
    assert not pos_l["float32-strided"].flags.c_contiguous
    assert not pos_l["float64-F"].flags.c_contiguous
    for key in pos_l:
        img = small_render(rbfvol.Scene(pos_l[key], rad_l[key], val_l[key]))
        assert np.array_equal(img, base), key


def test_image_is_h_w_4_float32_and_writable(cloud):
    xyz, radii, values = cloud
    img = small_render(rbfvol.Scene(xyz, radii, values))
    assert img.shape == (40, 48, 4) and img.dtype == np.float32 and img.flags.c_contiguous
    img[0, 0, 0] = 5.0  # owns its (C framebuffer) memory; writable


def test_scalar_radius_and_value_equal_constant_arrays(cloud):
    xyz, _, _ = cloud
    a = small_render(rbfvol.Scene(xyz, 0.05, 1.5))
    b = small_render(rbfvol.Scene(xyz, np.full(300, 0.05), np.full(300, 1.5)))
    # the library's constant-radius kernel pre-scales its tables, so the two agree
    # to float rounding, not bit for bit
    assert a[..., 3].max() > 0.1 and np.abs(a - b).max() <= 1e-4


@pytest.mark.parametrize("shape", [(10, 2), (10, 4), (30,), (2, 5, 3), (0, 3)])
def test_wrong_position_shape_is_value_error(shape):
    with pytest.raises(ValueError, match="positions must have shape"):
        rbfvol.Scene(np.zeros(shape))


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_nonfinite_position_is_library_error(bad):
    xyz = np.zeros((4, 3))
    xyz[2, 1] = bad
    with pytest.raises(rbfvol.RbfError) as e:
        rbfvol.Scene(xyz)
    assert e.value.status == "RBF_ERR_NONFINITE_POSITION"
    assert "particle 2, y" in str(e.value)  # the library's own message


@pytest.mark.parametrize("radius", [0.0, -1.0, np.nan])
def test_bad_radius_is_library_error(radius):
    r = np.full(4, 0.1)
    r[3] = radius
    with pytest.raises(rbfvol.RbfError) as e:
        rbfvol.Scene(np.zeros((4, 3)), radii=r)
    assert e.value.status == "RBF_ERR_BAD_RADIUS"


def test_nan_value_is_library_error():
    with pytest.raises(rbfvol.RbfError) as e:
        rbfvol.Scene(np.zeros((4, 3)), values=[1, 2, np.nan, 4])
    assert e.value.status == "RBF_ERR_NONFINITE_VALUE"


def test_length_mismatch_is_library_error():
    with pytest.raises(rbfvol.RbfError) as e:
        rbfvol.Scene(np.zeros((4, 3)), radii=np.full(5, 0.1))
    assert e.value.status == "RBF_ERR_SIZE_MISMATCH"


def test_wrong_radii_shape_and_dtype():
    with pytest.raises(ValueError, match="radii must have shape"):
        rbfvol.Scene(np.zeros((4, 3)), radii=np.ones((4, 1)))
    with pytest.raises(TypeError):
        rbfvol.Scene(np.zeros((4, 3), dtype=complex))
    with pytest.raises(TypeError):
        rbfvol.Scene([["a", "b", "c"]])
    with pytest.raises(TypeError):
        rbfvol.Scene(np.zeros((4, 3)), fields=np.zeros(4))  # float ids
    with pytest.raises(ValueError):
        rbfvol.Scene(np.zeros((4, 3)), fields=[0, 1, -1, 0])


def test_render_parameter_errors_carry_the_library_message(cloud):
    s = rbfvol.Scene(*cloud)
    with pytest.raises(rbfvol.RbfError, match="RBF_ERR_BAD_DT") as e:
        small_render(s, dt=float("nan"))
    assert e.value.code > 0 and isinstance(e.value, ValueError)
    with pytest.raises(rbfvol.RbfError, match="RBF_ERR_BAD_SIGMA"):
        small_render(s, sigma=-1.0)
    with pytest.raises(rbfvol.RbfError, match="RBF_ERR_BAD_CAMERA"):
        s.render(rbfvol.Camera.look_at((1, 1, 1), (1, 1, 1)), width=8, height=8)
    with pytest.raises(rbfvol.RbfError, match="RBF_ERR_BAD_IMAGE_SIZE"):
        s.render(width=0, height=8)
    with pytest.raises(rbfvol.RbfError, match="RBF_ERR_BAD_TRANSFER_FUNCTION"):
        s.render(transfer_functions=rbfvol.TransferFunction([[1, 0, 0, 0, 0], [0, 1, 1, 1, 1]]),
                     width=8, height=8)
    with pytest.raises(rbfvol.RbfError, match="RBF_ERR_BAD_PARAMETER"):
        small_render(s, isa="mmx")
    with pytest.raises(TypeError, match="sigmaa"):
        small_render(s, sigmaa=2.0)


def test_fields_and_transfer_function_count(cloud):
    xyz, radii, values = cloud
    ids = np.arange(300) % 3
    s = rbfvol.Scene(xyz, radii, values, fields=ids)
    assert s.num_fields == 3
    with pytest.raises(ValueError, match="3 fields"):
        s.render(transfer_functions=["viridis", "grey"], width=8, height=8)
    img = s.render(transfer_functions=["viridis", "grey", "heat"], width=8, height=8)
    assert img.shape == (8, 8, 4)
    with pytest.raises(rbfvol.RbfError) as e:
        rbfvol.Scene(xyz, fields=ids, num_fields=2)
    assert e.value.status == "RBF_ERR_BAD_FIELD_ID"


def test_update_replaces_one_array(cloud):
    xyz, radii, values = cloud
    s = rbfvol.Scene(xyz, radii, np.ones(300))
    s.update(values=values)
    assert np.array_equal(small_render(s), small_render(rbfvol.Scene(xyz, radii, values)))


def test_a_reused_framebuffer_holds_nothing_of_its_last_frame(cloud):
    """Dropped images' framebuffers are reused for the next render of that size:
    a frame of nothing after bright frames must still be all zeros."""
    import gc
    s = rbfvol.Scene(*cloud)
    away = rbfvol.Camera.look_at((0.5, 0.5, 3.0), (0.5, 0.5, 9.0))
    for render in (s.render, s.render_reference):
        for _ in range(3):
            bright = small_render(s)
            assert bright[..., 3].max() > 0.1
            del bright
            gc.collect()
        empty = render(away, "viridis", 48, 40, dt=0.02, threads=1)
        assert not empty.any()


def test_float64_positions_far_from_the_origin_keep_their_precision(cloud):
    """float64 positions go to rbf_scene_set_positions_d: a cloud 1e7 from the
    origin (float32 spacing there: 1) renders like the same cloud at the origin."""
    xyz, radii, values = cloud
    near = small_render(rbfvol.Scene(xyz.astype(np.float64), radii, values))
    off = np.array([1e7, -2e7, 5e6])
    far_scene = rbfvol.Scene(xyz.astype(np.float64) + off, radii, values)
    cam = rbfvol.Camera.look_at(np.array((0.5, 0.6, 2.2)) + off, np.array((0.5, 0.5, 0.5)) + off,
                                fovy=40)
    far = far_scene.render(cam, rbfvol.colormap("viridis", 0.0, 2.0, 0.0, 8.0), 48, 40,
                           dt=0.02, sigma=2.5, threads=1)
    assert near[..., 3].max() > 0.1
    assert np.abs(far - near).max() < 1e-3
