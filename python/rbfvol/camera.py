"""Cameras: an explicit look-at, an orbit around a centre, or one fitted to a scene."""
import math
import numbers
from dataclasses import dataclass

import numpy as np

from . import _core


def _vec3(v, what):
    a = np.asarray(v, dtype=np.float64)
    if a.shape != (3,) or not np.all(np.isfinite(a)):
        raise ValueError(f"{what} must be 3 finite numbers, got {v!r}")
    return tuple(float(x) for x in a)


def _positive(v, what):
    """A finite number > 0, refused naming it otherwise."""
    if isinstance(v, (bool, np.bool_)) or not isinstance(v, numbers.Real):
        raise TypeError(f"{what} must be a number, got {type(v).__name__}")
    v = float(v)
    if not (math.isfinite(v) and v > 0.0):
        raise ValueError(f"{what} must be finite and > 0, got {v!r}")
    return v


@dataclass
class Camera:
    """A pinhole (perspective) or orthographic camera, as rbf_camera.

    eye, target, up are world-space points/direction; fovy is the vertical
    field of view in degrees (perspective); height the world height of the
    view (orthographic). The library checks the geometry when rendering
    (eye == target, up parallel to the view: RbfError RBF_ERR_BAD_CAMERA)."""

    eye: tuple = (0.0, 0.0, 3.0)
    target: tuple = (0.0, 0.0, 0.0)
    up: tuple = (0.0, 1.0, 0.0)
    fovy: float = 45.0
    projection: str = "perspective"
    height: float = 1.0

    @classmethod
    def look_at(cls, eye, target, up=(0, 1, 0), fovy=45.0, projection="perspective", height=1.0):
        """A camera at `eye` looking at `target`."""
        return cls(_vec3(eye, "eye"), _vec3(target, "target"), _vec3(up, "up"), float(fovy),
                   projection, float(height))

    @classmethod
    def orbit(cls, center, distance, azimuth=0.0, elevation=0.0, up=(0, 1, 0), fovy=45.0,
              projection="perspective", height=1.0):
        """A camera `distance` away from `center`, looking at it. azimuth (degrees)
        turns about `up` starting from +z; elevation (degrees) lifts towards `up`."""
        c = np.array(_vec3(center, "center"))
        eye = c + float(distance) * _direction(azimuth, elevation, up)
        return cls.look_at(eye, c, up, fovy, projection, height)

    @classmethod
    def fit(cls, scene_or_bounds, azimuth=None, elevation=None, up=None, fovy=None,
            projection=None, aspect=1.0, fill=0.85, sigma=2.0, view=None, keep_outliers=False,
            margin=None):
        """A camera that frames the whole scene (or a (lo, hi) box), by the
        library's camera fit (rbf_camera_fit, the one rbfrender and rbfview use):
        the particles' supports (spheres of sigma times each radius, their exact
        silhouettes) span `fill` of the image width or height, whichever limits
        (aspect = width / height), centred; far outliers are left out unless
        keep_outliers. The direction is a named `view` ("iso", "x", "-x", "y",
        "-y", "z", "-z": orthographic for the axis ones) or an orbit at
        `azimuth`/`elevation` degrees about `up`; with neither it is "iso", as
        rbfrender's first view of a file. `up` replaces the view's up; `fovy`
        and `projection` replace the view's. margin (older spelling) is 1 / fill."""
        if view is not None and (azimuth is not None or elevation is not None):
            raise ValueError("Camera.fit takes a view or azimuth/elevation, not both")
        if view is not None and not isinstance(view, str):
            raise TypeError(f"view must be a name such as 'iso' or 'z', got {type(view).__name__}")
        if margin is not None:
            fill = 1.0 / _positive(margin, "margin")
        aspect, fill, sigma = (_positive(v, w) for v, w in
                               ((aspect, "aspect"), (fill, "fill"), (sigma, "sigma")))
        if fill > 1.0:
            raise ValueError(f"fill must be in (0, 1], got {fill!r}")
        up = None if up is None else _vec3(up, "up")
        if azimuth is None and elevation is None:
            spec = list(_core.camera_fit_spec(view or "iso", up))
        else:
            spec = list(_core.camera_fit_spec("iso", None))
            u = up or (0.0, 1.0, 0.0)
            spec[1] = tuple(float(x) for x in _direction(azimuth or 0.0, elevation or 0.0, u))
            spec[2] = u
        if projection is not None:
            spec[0] = _projection_code(projection)
        if fovy is not None:
            fovy = _positive(fovy, "fovy")
            if spec[0] == _core.PERSPECTIVE and not fovy < 180.0:
                raise ValueError(f"fovy must be in (0, 180) degrees, got {fovy!r}")
            spec[3] = fovy
        spec[4], spec[5], spec[6] = fill, aspect, bool(keep_outliers)
        if isinstance(scene_or_bounds, (tuple, list)) and len(scene_or_bounds) == 2:
            lo, hi = (_vec3(b, w) for b, w in zip(scene_or_bounds, ("lo", "hi")))
            corners = np.array([[(lo, hi)[(k >> a) & 1][a] for a in range(3)] for k in range(8)],
                               dtype=np.float32)
            t = _core.camera_fit_points(corners, tuple(spec))
        elif callable(getattr(scene_or_bounds, "_fit_camera", None)):
            t = scene_or_bounds._fit_camera(float(sigma), tuple(spec))[0]
        else:
            raise TypeError("Camera.fit needs a Scene or (lo, hi) bounds of 3 numbers each, "
                            f"got {type(scene_or_bounds).__name__}")
        proj, eye, target, cam_up, cam_fovy, height = t
        return cls(tuple(eye), tuple(target), tuple(cam_up), float(cam_fovy),
                   "perspective" if proj == _core.PERSPECTIVE else "orthographic", float(height))

    def _as_tuple(self):
        return (_projection_code(self.projection), _vec3(self.eye, "eye"), _vec3(self.target, "target"), _vec3(self.up, "up"),
                float(self.fovy), float(self.height))


def _projection_code(projection):
    proj = {"perspective": _core.PERSPECTIVE, "orthographic": _core.ORTHOGRAPHIC}.get(projection) \
        if isinstance(projection, str) else None
    if proj is None:
        raise ValueError(f"projection must be 'perspective' or 'orthographic', got {projection!r}")
    return proj


def _direction(azimuth, elevation, up):
    """Unit vector from the centre to the eye, in a frame whose y is `up`."""
    u = np.array(_vec3(up, "up"))
    u /= np.linalg.norm(u)
    # a reference "front" axis perpendicular to up: +z unless up is along z
    ref = np.array([0.0, 0.0, 1.0]) if abs(u[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
    front = ref - u * np.dot(ref, u)
    front /= np.linalg.norm(front)
    side = np.cross(u, front)
    az, el = math.radians(float(azimuth)), math.radians(float(elevation))
    el = max(min(el, math.radians(89.9)), math.radians(-89.9))  # keep up off the view axis
    return math.cos(el) * (math.cos(az) * front + math.sin(az) * side) + math.sin(el) * u
