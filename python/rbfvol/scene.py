"""Scene: particles from numpy arrays, rendered to an (H, W, 4) float32 image.

Copies (docs/python.md, "Copies"): the C setters copy every array into the scene,
so rbfvol never keeps a reference to yours. Before that copy the binding converts
only when it must: a C-contiguous (N, 3) float32 or float64 positions array (and
float32 C-contiguous (N,) radii/values, uint32 C-contiguous fields) is handed to
the C setter as it is; any other layout (Fortran order, a strided view) or dtype
is first converted into one temporary C-contiguous array. The rendered image is the C framebuffer itself, wrapped without a copy.

The Scene keeps a reference to the arrays it handed to the C setters (yours when
no conversion was needed) until the next update(): colour maps given by name
take their value range and opacity from a quick look at the field through the
camera, as rbfrender does for a file (Scene.auto_range)."""
import numpy as np

from . import _core
from .camera import Camera
from . import transfer

_QUALITY = {"low": 0, "medium": 1, "high": 2}


def _float_array(a, what, shape_ok, shape_text, dtype=np.float32):
    arr = np.asarray(a)
    if arr.dtype.kind not in "fiu":
        raise TypeError(f"{what} must be a real numeric array (float32 or float64), got dtype {arr.dtype}")
    if not shape_ok(arr.shape):
        raise ValueError(f"{what} must have shape {shape_text}, got {arr.shape}")
    # No copy when it already has this dtype and is C-contiguous
    # (np.ascontiguousarray returns the same buffer then); otherwise one conversion.
    return np.ascontiguousarray(arr, dtype=dtype)


def _per_particle(a, n, what):
    """A scalar -> float; an (n,) array -> float32 C-contiguous."""
    if np.ndim(a) == 0:
        return float(a)
    return _float_array(a, what, lambda s: len(s) == 1, f"({n},) or a scalar")


class Scene:
    """Particles with Gaussian kernels, committed (BVH built) on construction.

    positions: (N, 3) array; radii, values: a scalar or (N,) arrays (default 1:
    the library's defaults); fields: (N,) integer field ids in [0, num_fields)
    (default one field; num_fields defaults to max id + 1); field_names: labels
    for the fields (the helpers fill them with element symbols); attribute:
    (N,) per-particle values to colour by (render's attribute_colormap).
    Arrays may be float32 or float64, C-contiguous or not (see the module doc for
    when a conversion copy is made). Bad arrays raise ValueError/TypeError (shape,
    dtype) or RbfError (the library's check: NaN/Inf, radius <= 0, lengths)."""

    def __init__(self, positions, radii=None, values=None, fields=None, attribute=None, *,
                 num_fields=None, field_names=None, bvh_quality="medium", leaf_size=32):
        self._core = _core.Scene()
        self.field_names = None
        self._median_radius = 1.0
        self._max_abs_value = 1.0
        self._attribute_range = None
        self._arrays = {"radii": 1.0, "values": 1.0, "fields": None}  # for auto_range
        self._auto_cache = None
        if bvh_quality not in _QUALITY:
            raise ValueError(f"bvh_quality must be one of {list(_QUALITY)}, got {bvh_quality!r}")
        self._core.set_bvh_options(_QUALITY[bvh_quality], int(leaf_size))
        self.update(positions, radii, values, fields, attribute, num_fields=num_fields,
                    field_names=field_names)

    def update(self, positions=None, radii=None, values=None, fields=None, attribute=None, *,
               num_fields=None, field_names=None):
        """Replaces the given arrays (the others stay) and commits again."""
        if positions is not None:
            # float32 goes to rbf_scene_set_positions; anything else (float64, ints)
            # to rbf_scene_set_positions_d, which keeps the precision of data far
            # from the origin (the library centres in double)
            f32 = np.asarray(positions).dtype == np.float32
            pos = _float_array(positions, "positions",
                               lambda s: len(s) == 2 and s[1] == 3 and s[0] > 0, "(N, 3) with N > 0",
                               np.float32 if f32 else np.float64)
            (self._core.set_positions if f32 else self._core.set_positions_d)(pos)
            self.num_particles = pos.shape[0]
            self._arrays["positions"] = pos
        n = self.num_particles
        if radii is not None:
            r = _per_particle(radii, n, "radii")
            if isinstance(r, float):
                self._core.set_radius(r)
                self._median_radius = r
                self._arrays["radii"] = r
            else:
                self._core.set_radii(r)
                self._arrays["radii"] = r
                self._median_radius = float(np.median(r)) if len(r) else 1.0
        if values is not None:
            v = _per_particle(values, n, "values")
            if isinstance(v, float):
                self._core.set_value(v)
                self._arrays["values"] = v
                self._max_abs_value = abs(v)
            else:
                self._core.set_values(v)
                self._arrays["values"] = v
                self._max_abs_value = float(np.max(np.abs(v))) if len(v) else 1.0
        if fields is not None:
            ids = np.asarray(fields)
            if ids.dtype.kind not in "iu" or ids.ndim != 1:
                raise TypeError(f"fields must be a 1-D integer array of field ids, got dtype {ids.dtype}, shape {ids.shape}")
            if ids.size and ids.min() < 0:
                raise ValueError(f"fields must be >= 0, got {ids.min()}")
            m = int(num_fields) if num_fields is not None else (int(ids.max()) + 1 if ids.size else 1)
            ids32 = np.ascontiguousarray(ids, dtype=np.uint32)
            self._core.set_fields(ids32, m)
            self._arrays["fields"] = ids32
        elif num_fields is not None and int(num_fields) != 1:
            raise ValueError("num_fields > 1 needs fields (the field id of every particle)")
        if attribute is not None:
            if not _core.HAS_ANALYSIS:
                raise NotImplementedError("this build of the rbfvol library has no attribute colouring")
            a = _per_particle(attribute, n, "attribute")
            a = np.full(n, a, dtype=np.float32) if isinstance(a, float) else a
            self._core.set_attribute(a)
            self._attribute_range = (float(a.min()), float(a.max())) if len(a) else (0.0, 1.0)
        self._core.commit()
        self._auto_cache = None
        self._info = self._core.info()
        self.num_fields = self._info["num_fields"]
        if field_names is not None:
            if len(field_names) != self.num_fields:
                raise ValueError(f"{len(field_names)} field names for {self.num_fields} fields")
            self.field_names = list(field_names)
        return self

    def info(self):
        """rbf_scene_info as a dict (bounds, max_radius, BVH size, bytes, build_ms)."""
        return dict(self._info)

    def camera(self, azimuth=0.0, elevation=0.0, **kw):
        """A camera that frames the scene (Camera.fit)."""
        return Camera.fit(self, azimuth, elevation, **kw)

    def default_range(self):
        """(v0, v1, a0, a1) used for transfer functions given by name: values from
        0 to the largest |value| (a lone particle's peak field), extinction from 0
        to 1 / median radius. A starting point; pass a TransferFunction to choose."""
        return (0.0, self._max_abs_value, 0.0, 1.0 / self._median_radius)

    def auto_range(self, camera=None, width=512, height=512, sigma=2.0, kappa=1.0):
        """Per field, the (v0, v1, a0, a1) that colour maps given by name span:
        what rbfrender chooses for a file (docs/tools.md, "Colours from the
        data"), from Phi sampled on 64 x 64 rays through the camera: values from
        0 to the 99.5th percentile of the nonzero Phi of that field, and the peak
        extinction a1 at which the median ray that meets a support reaches opacity
        0.78. Falls back to default_range() for every field when nothing is in
        view, the field takes both signs, or there are more than 16 fields."""
        if not (width > 0 and height > 0):  # render() then says what is wrong
            return [self.default_range()] * self.num_fields
        camera = self._camera_for(camera, width, height, {"sigma": sigma})
        key = (camera._as_tuple(), round(width / height, 6), float(sigma), float(kappa))
        if self._auto_cache is not None and self._auto_cache[0] == key:
            return list(self._auto_cache[1])
        ranges = [self.default_range()] * self.num_fields
        if self.num_fields <= 16:
            pos = self._arrays["positions"]
            # centred in double, then float32: data far from the origin keeps its detail
            centre = pos.mean(axis=0, dtype=np.float64)
            xyz = np.ascontiguousarray(pos - centre, dtype=np.float32)
            r, v = self._arrays["radii"], self._arrays["values"]
            t = camera._as_tuple()
            got = _core.auto_classify(
                xyz, None if isinstance(r, float) else r, r if isinstance(r, float) else 1.0,
                None if isinstance(v, float) else v, v if isinstance(v, float) else 1.0,
                self._arrays["fields"], self.num_fields,
                [float(e) for e in np.subtract(t[1], centre)],
                [float(e) for e in np.subtract(t[2], centre)], list(t[3]), t[0], t[4], t[5],
                int(width), int(height), float(sigma), float(kappa), False)
            if got is not None and not got["signed"]:
                ranges = [(lo, hi, 0.0, got["a_max"]) for lo, hi in got["field_ranges"]]
        self._auto_cache = (key, ranges)
        return list(ranges)

    def render(self, camera=None, transfer_functions=None, width=512, height=512, *, dt=None,
               return_stats=False, **params):
        """Renders one frame with rbf_render; returns an (height, width, 4) float32
        array (linear, premultiplied RGBA, row 0 at the top), or (image, stats)
        with return_stats=True. The GIL is released while the frame renders, so
        other Python threads (and other renders) run meanwhile.

        camera: a Camera (default: Camera.fit of the scene for this aspect).
        transfer_functions: one per field, or one for all (TransferFunction, a
        colour-map name, a matplotlib Colormap, an (M, 5) array); default viridis.
        Names and Colormaps span auto_range() for this camera (from the data).
        dt: sample spacing (default half the median radius). Other keywords are
        rbf_render_params fields: sigma, kappa, opacity_scale, alpha_ext,
        buffer_len, threads, tile_size, isa ("auto", "scalar", "sse", "avx2",
        "avx512"), exp_mode ("accurate", "fast"), kernel ("gaussian"; "smooth" only
        in render_reference and projections), count_work, background; shading:
        lighting (bool), light_dir (3 numbers towards the light; default a
        headlight), ambient, diffuse, specular, shininess; attribute_colormap
        (colour by the scene's attribute: a TransferFunction, name or matplotlib
        Colormap, by name spanning the attribute's range; its A is unused);
        visible_fields (a bit mask, or a list of field indices to show);
        opaque spheres: sphere_scale (ball radius / particle radius, 0 = none),
        sphere_fields (mask or list of fields drawn as balls), sphere_colors
        ((num_fields, 3) linear RGB); target_error (rbf_render picks sigma, dt,
        alpha_ext and exp mode for this max error; stats' predicted_error);
        an unknown keyword is a TypeError. Library errors raise RbfError."""
        return self._render(camera, transfer_functions, width, height, dt, return_stats,
                            params, reference=False)

    def render_reference(self, camera=None, transfer_functions=None, width=512, height=512, *,
                         dt=None, return_stats=False, **params):
        """The same frame by rbf_render_reference: the direct method in double
        precision (no BVH, no packets; slow). Same arguments as render()."""
        return self._render(camera, transfer_functions, width, height, dt, return_stats,
                            params, reference=True)

    def render_projection(self, camera=None, width=512, height=512, *, return_stats=False,
                          reference=False, **params):
        """Projection mode (rbf_render_projection, docs/accuracy.md): per pixel and
        field the line integral of the field along the ray (column density), in
        closed form per particle, no dt. Returns an (height, width, num_fields)
        array, float32 (float64 with reference=True: the library's sum over every
        particle without the BVH, slow). Keywords: sigma, kappa, kernel, threads.
        colorize_projection() maps it to an image."""
        camera = self._camera_for(camera, width, height, params)
        params = dict(params, width=int(width), height=int(height))
        self._resolve_feature_params(params)
        values, stats = self._core.projection(camera._as_tuple(), params, bool(reference))
        return (values, stats) if return_stats else values

    def _resolve_feature_params(self, params):
        """visible_fields as a list -> bit mask; attribute_colormap -> (M, 5) array."""
        for key in ("visible_fields", "sphere_fields"):
            self._field_mask(params, key)
        if params.get("sphere_colors") is not None:
            c = np.ascontiguousarray(params["sphere_colors"], dtype=np.float32)
            if c.shape != (self.num_fields, 3):
                raise ValueError(f"sphere_colors must have shape ({self.num_fields}, 3), got {c.shape}")
            params["sphere_colors"] = c
        cmap = params.get("attribute_colormap")
        if cmap is not None:
            lo, hi = self._attribute_range or (0.0, 1.0)
            if hi <= lo:
                hi = lo + 1.0
            params["attribute_colormap"] = transfer.resolve(cmap, 1, (lo, hi, 1.0, 1.0))[0]

    def _field_mask(self, params, key):
        """A list of field indices -> the bit mask the library takes."""
        vis = params.get(key)
        if vis is not None and not isinstance(vis, (int, np.integer)):
            mask = 0
            for m in vis:
                if not 0 <= int(m) < min(64, self.num_fields):
                    raise ValueError(f"{key}: field {m} not in [0, {self.num_fields})")
                mask |= 1 << int(m)
            if mask == 0:
                raise ValueError(f"{key}: an empty list would mean every field (mask 0)")
            params[key] = mask

    def _camera_for(self, camera, width, height, params):
        if camera is not None:
            return camera
        aspect = width / height if width > 0 and height > 0 else 1.0  # else the library says why
        return Camera.fit(self, aspect=aspect, sigma=params.get("sigma", 2.0))

    def _render(self, camera, tfs, width, height, dt, return_stats, params, reference):
        camera = self._camera_for(camera, width, height, params)
        params = dict(params, width=int(width), height=int(height),
                      dt=float(dt) if dt is not None else 0.5 * self._median_radius)
        self._resolve_feature_params(params)
        ranges = (self.auto_range(camera, width, height, params.get("sigma", 2.0),
                                  params.get("kappa", 1.0))
                  if transfer.needs_range(tfs) else self.default_range())
        tfns = transfer.resolve(tfs, self.num_fields, ranges)
        image, stats = self._core.render(camera._as_tuple(), tfns, params, reference)
        return (image, stats) if return_stats else image


def colorize_projection(values, colormap, field=0, log_scale=False):
    """Field `field` of a render_projection() result through a transfer function
    (its colour at the value, or at log10 of it with log_scale: x is then in
    decades; A clamped to [0, 1], colour premultiplied), by
    rbf_projection_colorize. Returns an (H, W, 4) float32 image."""
    v = np.ascontiguousarray(values, dtype=np.float32)
    if v.ndim != 3:
        raise ValueError(f"values must have shape (H, W, num_fields), got {v.shape}")
    tf = transfer.resolve(colormap, 1, (0.0, float(np.max(v)) if v.size else 1.0, 0.0, 1.0))[0]
    return _core.projection_colorize(v, int(field), tf, bool(log_scale))
