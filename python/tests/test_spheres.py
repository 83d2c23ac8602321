"""Opaque spheres and target error through Python (rbf_render_params'
sphere_scale, sphere_fields, sphere_colors, target_error)."""
import numpy as np
import pytest

import rbfvol


def test_one_ball_is_opaque_where_it_is_hit_and_coloured():
    s = rbfvol.Scene(np.array([[0.0, 0.0, 0.0], [5.0, 0.0, 0.0]]), radii=0.5,
                     fields=[0, 1])
    cam = rbfvol.Camera.look_at((0, 0, 5), (0, 0, 0), projection="orthographic", height=3.0)
    clear = [rbfvol.TransferFunction([[0, 0, 0, 0, 0], [1, 0, 0, 0, 0]])] * 2  # no volume
    img = s.render(cam, clear, 31, 31, dt=0.05, sphere_scale=1.0, sphere_fields=[0],
                   sphere_colors=[(1.0, 0.0, 0.0), (0.0, 1.0, 0.0)])
    assert img[15, 15, 3] == 1.0 and img[0, 0, 3] == 0.0
    r, g, b = img[15, 15, :3]  # red ball; the specular highlight adds white to all three
    assert r > g + 0.5 and g == b
    ref = s.render_reference(cam, clear, 31, 31, dt=0.05, sphere_scale=1.0, sphere_fields=0b1,
                             sphere_colors=[(1.0, 0.0, 0.0), (0.0, 1.0, 0.0)])
    assert np.abs(img - ref).max() < 1e-3
    with pytest.raises(ValueError):
        s.render(cam, clear, 8, 8, sphere_scale=1.0, sphere_colors=[(1, 0, 0)])
    with pytest.raises(rbfvol.RbfError):
        s.render(cam, clear, 8, 8, sphere_scale=-1.0)


def test_target_error_is_passed(cloud):
    s = rbfvol.Scene(*cloud)
    img, st = s.render(width=16, height=16, target_error=1e-3, return_stats=True)
    assert img.shape == (16, 16, 4) and st["predicted_error"] > 0
    with pytest.raises(rbfvol.RbfError):
        s.render(width=16, height=16, target_error=5.0)
