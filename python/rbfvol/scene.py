"""Scene: particles from numpy arrays, rendered to an (H, W, 4) float32 image.

Ownership (docs/python.md, "Copies and ownership"): a Scene never keeps a
reference to a caller's array. What it keeps for itself (every input, so that an
update can rebuild the scene and auto_range can sample the field) is its own
read-only copy: the converted array when a conversion was needed, else a copy.

Atomicity (docs/python.md, "Threads and the GIL"): everything one committed
scene is (the C scene and the Python-side numbers derived from the same inputs)
lives in one immutable _State. update() builds a new _State aside, C scene
committed, and only then swaps it in with one attribute assignment; every render
entry point takes self._state once and uses only that. A render running during
an update therefore renders the old state, a render after it the new one, never
a mixture, and a failed update leaves the old state in place."""
import math
import numbers
import threading

import numpy as np

from . import _core
from .camera import Camera
from . import transfer

_QUALITY = {"low": 0, "medium": 1, "high": 2}


def _float_array(a, what, shape_ok, shape_text, dtype=np.float32):
    """a as a C-contiguous array of dtype that the Scene owns (never the caller's buffer)."""
    if a is None or isinstance(a, (str, bytes, dict)):
        raise TypeError(f"{what} must be a numeric array, got {type(a).__name__}")
    try:
        arr = np.asarray(a)
    except (TypeError, ValueError) as e:
        raise TypeError(f"{what} must be a numeric array: {e}") from None
    if arr.dtype.kind not in "fiu":
        raise TypeError(f"{what} must be a real numeric array (float32 or float64), got dtype {arr.dtype}")
    if not shape_ok(arr.shape):
        raise ValueError(f"{what} must have shape {shape_text}, got {arr.shape}")
    return _owned(np.ascontiguousarray(arr, dtype=dtype), arr)


def _owned(converted, given):
    """converted, or a copy of it when it still shares memory with the caller's
    array (np.ascontiguousarray returns the same buffer when no conversion is
    needed); made read-only so nothing inside the package changes it either."""
    if np.may_share_memory(converted, given):
        converted = converted.copy()
    converted.flags.writeable = False
    return converted


def _per_particle(a, n, what):
    """A scalar -> float; an (n,) array -> float32 C-contiguous (owned)."""
    if isinstance(a, (str, bytes)):
        raise TypeError(f"{what} must be a number or an (N,) array, got {type(a).__name__}")
    if np.ndim(a) == 0:
        try:
            return float(a)
        except (TypeError, ValueError):
            raise TypeError(f"{what} must be a number or an (N,) array, got {type(a).__name__}") from None
    return _float_array(a, what, lambda s: len(s) == 1, f"({n},) or a scalar")


def _count(v, what, minimum=None):
    """An integer argument: int, numpy integer, or an integral float; anything
    else (65.5, "64", None) is refused naming it rather than truncated."""
    if isinstance(v, (bool, np.bool_)):
        raise TypeError(f"{what} must be an integer, got {v!r}")
    if isinstance(v, numbers.Integral):
        v = int(v)
    elif isinstance(v, numbers.Real):
        if not (math.isfinite(v) and float(v).is_integer()):
            raise ValueError(f"{what} must be an integer, got {v!r}")
        v = int(v)
    else:
        raise TypeError(f"{what} must be an integer, got {type(v).__name__}")
    if minimum is not None and v < minimum:
        raise ValueError(f"{what} must be >= {minimum}, got {v}")
    return v


def _image_size(width, height):
    """(width, height) as integers the library takes: a size it refuses is the
    RbfError render's framebuffer gives (RBF_ERR_BAD_IMAGE_SIZE), raised before
    any camera fit, field sample or output allocation."""
    width, height = _count(width, "width"), _count(height, "height")
    _core.check_image_size(width, height)
    return width, height


def _field_ids(fields):
    """(N,) integer field ids -> owned uint32; refuses ids uint32 cannot hold
    (an int64 id >= 2**32 would otherwise wrap to a small, valid-looking id)."""
    if fields is None or isinstance(fields, (str, bytes, dict)):
        raise TypeError(f"fields must be a 1-D integer array of field ids, got {type(fields).__name__}")
    ids = np.asarray(fields)
    if ids.dtype.kind not in "iu" or ids.ndim != 1:
        raise TypeError(f"fields must be a 1-D integer array of field ids, got dtype {ids.dtype}, shape {ids.shape}")
    if ids.size and ids.min() < 0:
        raise ValueError(f"fields must be >= 0, got {ids.min()}")
    if ids.size and ids.max() > np.iinfo(np.uint32).max:
        raise ValueError(f"fields: id {ids.max()} does not fit in 32 bits (field ids are uint32)")
    return _owned(np.ascontiguousarray(ids, dtype=np.uint32), ids)


class _State:
    """One committed scene: the C scene and what the Python side derived from the
    same inputs. Never changed after construction (but for the auto_range cache,
    which is keyed by its arguments), so a render that took it sees one whole scene."""

    def __init__(self, inputs, bvh):
        core = _core.Scene()
        core.set_bvh_options(*bvh)
        # the inputs are kept here (the Scene's own copies): the library's staged
        # copies would be a second one
        core.set_keep_staged(False)
        pos = inputs["positions"]
        (core.set_positions if pos.dtype == np.float32 else core.set_positions_d)(pos)
        r, v = inputs["radii"], inputs["values"]
        core.set_radius(r) if isinstance(r, float) else core.set_radii(r)
        core.set_value(v) if isinstance(v, float) else core.set_values(v)
        if inputs["fields"] is not None:
            core.set_fields(inputs["fields"], inputs["num_fields"])
        if inputs["attribute"] is not None:
            core.set_attribute(inputs["attribute"])
        core.commit()
        self.core = core
        self.inputs = inputs
        self._info = core.info()
        self.num_particles = pos.shape[0]
        self.num_fields = self._info["num_fields"]
        self.median_radius = r if isinstance(r, float) else (float(np.median(r)) if len(r) else 1.0)
        self.max_abs_value = abs(v) if isinstance(v, float) else (
            float(np.max(np.abs(v))) if len(v) else 1.0)
        a = inputs["attribute"]
        self.attribute_range = None if a is None else (
            (float(a.min()), float(a.max())) if len(a) else (0.0, 1.0))
        names = inputs["field_names"]
        self.field_names = list(names) if names is not None and len(names) == self.num_fields else None
        self.auto_cache = None

    def info(self):
        return dict(self._info)

    def _fit_camera(self, sigma, spec):  # what Camera.fit calls
        return self.core.fit_camera(sigma, spec)


class Scene:
    """Particles with Gaussian kernels, committed (BVH built) on construction.

    positions: (N, 3) array; radii, values: a scalar or (N,) arrays (default 1:
    the library's defaults); fields: (N,) integer field ids in [0, num_fields)
    (default one field; num_fields defaults to max id + 1); field_names: labels
    for the fields (the helpers fill them with element symbols); attribute:
    (N,) per-particle values to colour by (render's attribute_colormap).
    Arrays may be float32 or float64, C-contiguous or not; the Scene keeps its
    own copies (changing yours afterwards changes nothing). Bad arrays raise
    ValueError/TypeError (shape, dtype) or RbfError (the library's check:
    NaN/Inf, radius <= 0, lengths)."""

    def __init__(self, positions, radii=None, values=None, fields=None, attribute=None, *,
                 num_fields=None, field_names=None, bvh_quality="medium", leaf_size=32):
        if positions is None:
            raise TypeError("Scene() needs positions: an (N, 3) array of particle centres")
        if not isinstance(bvh_quality, str) or bvh_quality not in _QUALITY:
            raise ValueError(f"bvh_quality must be one of {list(_QUALITY)}, got {bvh_quality!r}")
        leaf_size = _count(leaf_size, "leaf_size")
        if not -2 ** 31 <= leaf_size < 2 ** 31:  # else the library's range check names it
            raise ValueError(f"leaf_size = {leaf_size} is out of range")
        self._bvh = (_QUALITY[bvh_quality], leaf_size)
        self._state = None
        self._update_lock = threading.Lock()  # one update at a time builds on the current state
        self.update(positions, radii, values, fields, attribute, num_fields=num_fields,
                    field_names=field_names)

    # the current state's numbers, read-only
    num_particles = property(lambda self: self._state.num_particles)
    num_fields = property(lambda self: self._state.num_fields)
    field_names = property(lambda self: self._state.field_names)
    _core = property(lambda self: self._state.core)

    def update(self, positions=None, radii=None, values=None, fields=None, attribute=None, *,
               num_fields=None, field_names=None):
        """Replaces the given arrays (the others stay) and commits again, as one
        step: renders running meanwhile finish with the old scene, later ones
        get the new one, and when the update fails (RbfError, ValueError, ...)
        the scene is exactly as before."""
        with self._update_lock:
            old = self._state
            inputs = dict(old.inputs) if old is not None else {
                "radii": 1.0, "values": 1.0, "fields": None, "num_fields": 1,
                "attribute": None, "field_names": None}
            if positions is not None:
                # float32 goes to rbf_scene_set_positions; anything else (float64, ints)
                # to rbf_scene_set_positions_d, which keeps the precision of data far
                # from the origin (the library centres in double)
                f32 = getattr(positions, "dtype", None) == np.float32
                inputs["positions"] = _float_array(
                    positions, "positions", lambda s: len(s) == 2 and s[1] == 3 and s[0] > 0,
                    "(N, 3) with N > 0", np.float32 if f32 else np.float64)
            n = inputs["positions"].shape[0]
            if radii is not None:
                inputs["radii"] = _per_particle(radii, n, "radii")
            if values is not None:
                inputs["values"] = _per_particle(values, n, "values")
            if fields is not None:
                ids = _field_ids(fields)
                inputs["fields"] = ids
                inputs["num_fields"] = (_count(num_fields, "num_fields") if num_fields is not None
                                        else (int(ids.max()) + 1 if ids.size else 1))
            elif num_fields is not None and _count(num_fields, "num_fields") != 1:
                raise ValueError("num_fields > 1 needs fields (the field id of every particle)")
            if attribute is not None:
                if not _core.HAS_ANALYSIS:
                    raise NotImplementedError("this build of the rbfvol library has no attribute colouring")
                a = _per_particle(attribute, n, "attribute")
                if isinstance(a, float):
                    a = np.full(n, a, dtype=np.float32)
                inputs["attribute"] = a
            if field_names is not None:
                if isinstance(field_names, (str, bytes)):
                    raise TypeError("field_names must be a list of names, one per field")
                inputs["field_names"] = [str(x) for x in field_names]
            state = _State(inputs, self._bvh)
            if field_names is not None and state.field_names is None:
                raise ValueError(f"{len(inputs['field_names'])} field names for {state.num_fields} fields")
            self._state = state  # the one step that makes the update visible
        return self

    def _fit_camera(self, sigma, spec):  # what Camera.fit calls
        return self._state._fit_camera(sigma, spec)

    def info(self):
        """rbf_scene_info as a dict (bounds, max_radius, BVH size, bytes, build_ms)."""
        return self._state.info()

    def camera(self, azimuth=None, elevation=None, **kw):
        """A camera that frames the scene (Camera.fit; with no direction, its "iso" view)."""
        return Camera.fit(self._state, azimuth, elevation, **kw)

    def default_range(self):
        """(v0, v1, a0, a1) used for transfer functions given by name: values from
        0 to the largest |value| (a lone particle's peak field), extinction from 0
        to 1 / median radius. A starting point; pass a TransferFunction to choose."""
        return _default_range(self._state)

    def auto_range(self, camera=None, width=512, height=512, sigma=2.0, kappa=1.0):
        """Per field, the (v0, v1, a0, a1) that colour maps given by name span:
        what rbfrender chooses for a file (docs/tools.md, "Colours from the
        data"), from Phi sampled on 64 x 64 rays through the camera: values from
        0 to the 99.5th percentile of the nonzero Phi of that field, and the peak
        extinction a1 at which the median ray that meets a support reaches opacity
        0.78. Falls back to default_range() for every field when nothing is in
        view, the field takes both signs, or there are more than 16 fields."""
        st = self._state
        return _auto_range(st, _camera(camera), _count(width, "width"), _count(height, "height"),
                           sigma, kappa)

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
        in render_reference and projections), count_work, background,
        adaptive_steps (bool: per-step dt from the local kernel scale),
        amplitude_tolerance (skip particles whose summed amplitude stays under
        it); shading:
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
        st = self._state
        width, height = _image_size(width, height)
        camera = _camera_for(st, camera, width, height, params)
        params = dict(params, width=width, height=height)
        _resolve_feature_params(st, params)
        values, stats = st.core.projection(camera._as_tuple(), params, bool(reference))
        return (values, stats) if return_stats else values

    def _render(self, camera, tfs, width, height, dt, return_stats, params, reference):
        st = self._state  # one state for the whole call, whatever update() does meanwhile
        width, height = _image_size(width, height)
        camera = _camera_for(st, camera, width, height, params)
        params = dict(params, width=width, height=height,
                      dt=_real(dt, "dt") if dt is not None else 0.5 * st.median_radius)
        _resolve_feature_params(st, params)
        ranges = (_auto_range(st, camera, width, height, params.get("sigma", 2.0),
                              params.get("kappa", 1.0))
                  if transfer.needs_range(tfs) else _default_range(st))
        tfns = transfer.resolve(tfs, st.num_fields, ranges, st.field_names)
        image, stats = st.core.render(camera._as_tuple(), tfns, params, reference)
        return (image, stats) if return_stats else image


def _real(v, what):
    """A real number argument, refused naming it when it is not one."""
    if isinstance(v, (bool, np.bool_)) or not isinstance(v, numbers.Real):
        raise TypeError(f"{what} must be a number, got {type(v).__name__}")
    return float(v)


def _camera(camera):
    if camera is not None and not isinstance(camera, Camera):
        raise TypeError(f"camera must be a rbfvol.Camera (Camera.look_at, .orbit, .fit) or None, "
                        f"got {type(camera).__name__}")
    return camera


def _usable_sigma(params):
    """sigma for fitting a camera and sampling the field: the given one when the
    library would take it; else its default, so the render itself refuses the
    bad sigma with the library's message naming it (not a camera fitted to an
    infinite support)."""
    sigma = params.get("sigma", 2.0)
    ok = isinstance(sigma, numbers.Real) and not isinstance(sigma, bool) and \
        math.isfinite(sigma) and 0.0 < sigma <= 1000.0
    return float(sigma) if ok else 2.0


def _camera_for(st, camera, width, height, params):
    camera = _camera(camera)
    if camera is not None:
        return camera
    aspect = width / height if width > 0 and height > 0 else 1.0  # else the library says why
    return Camera.fit(st, aspect=aspect, sigma=_usable_sigma(params))


def _default_range(st):
    return (0.0, st.max_abs_value, 0.0, 1.0 / st.median_radius)


def _auto_range(st, camera, width, height, sigma, kappa):
    """Scene.auto_range for state st."""
    try:
        _core.check_image_size(width, height)
    except _core.RbfError:  # render() then says what is wrong
        return [_default_range(st)] * st.num_fields
    sigma = _usable_sigma({"sigma": sigma})
    kappa = float(kappa) if isinstance(kappa, numbers.Real) and math.isfinite(kappa) else 1.0
    camera = _camera_for(st, camera, width, height, {"sigma": sigma})
    key = (camera._as_tuple(), round(width / height, 6), sigma, kappa)
    cache = st.auto_cache
    if cache is not None and cache[0] == key:
        return list(cache[1])
    ranges = [_default_range(st)] * st.num_fields
    if st.num_fields <= 16:
        pos = st.inputs["positions"]
        # centred in double, then float32: data far from the origin keeps its detail
        centre = pos.mean(axis=0, dtype=np.float64)
        xyz = np.ascontiguousarray(pos - centre, dtype=np.float32)
        r, v = st.inputs["radii"], st.inputs["values"]
        t = camera._as_tuple()
        got = _core.auto_classify(
            xyz, None if isinstance(r, float) else r, r if isinstance(r, float) else 1.0,
            None if isinstance(v, float) else v, v if isinstance(v, float) else 1.0,
            st.inputs["fields"], st.num_fields,
            [float(e) for e in np.subtract(t[1], centre)],
            [float(e) for e in np.subtract(t[2], centre)], list(t[3]), t[0], t[4], t[5],
            int(width), int(height), sigma, kappa, False)
        if got is not None and not got["signed"]:
            ranges = [(lo, hi, 0.0, got["a_max"]) for lo, hi in got["field_ranges"]]
    st.auto_cache = (key, ranges)
    return list(ranges)


def _resolve_feature_params(st, params):
    """visible_fields as a list -> bit mask; attribute_colormap -> (M, 5) array."""
    for key in ("visible_fields", "sphere_fields"):
        _field_mask(st, params, key)
    if params.get("sphere_colors") is not None:
        try:
            c = np.ascontiguousarray(params["sphere_colors"], dtype=np.float32)
        except (TypeError, ValueError):
            raise TypeError("sphere_colors must be a (num_fields, 3) array of linear RGB") from None
        if c.shape != (st.num_fields, 3):
            raise ValueError(f"sphere_colors must have shape ({st.num_fields}, 3), got {c.shape}")
        params["sphere_colors"] = c
    cmap = params.get("attribute_colormap")
    if cmap is not None:
        lo, hi = st.attribute_range or (0.0, 1.0)
        if hi <= lo:
            hi = lo + 1.0
        params["attribute_colormap"] = transfer.resolve(cmap, 1, (lo, hi, 1.0, 1.0))[0]


def _field_mask(st, params, key):
    """A list of field indices -> the bit mask the library takes."""
    vis = params.get(key)
    if vis is None:
        return
    if isinstance(vis, (bool, np.bool_)):
        raise TypeError(f"{key} must be a bit mask or a list of field indices, got {vis!r}")
    if isinstance(vis, (int, np.integer)):
        if not 0 <= int(vis) < 2 ** 64:
            raise ValueError(f"{key}: a bit mask must be in [0, 2**64), got {vis}")
        params[key] = int(vis)
        return
    if isinstance(vis, (str, bytes)) or not hasattr(vis, "__iter__"):
        raise TypeError(f"{key} must be a bit mask or a list of field indices, got {type(vis).__name__}")
    mask = 0
    for m in vis:
        m = _count(m, key)
        if not 0 <= m < min(64, st.num_fields):
            raise ValueError(f"{key}: field {m} not in [0, {st.num_fields})")
        mask |= 1 << m
    if mask == 0:
        raise ValueError(f"{key}: an empty list would mean every field (mask 0)")
    params[key] = mask


def colorize_projection(values, colormap, field=0, log_scale=False):
    """Field `field` of a render_projection() result through a transfer function
    (its colour at the value, or at log10 of it with log_scale: x is then in
    decades; A clamped to [0, 1], colour premultiplied), by
    rbf_projection_colorize. Returns an (H, W, 4) float32 image."""
    try:
        v = np.ascontiguousarray(values, dtype=np.float32)
    except (TypeError, ValueError) as e:
        raise TypeError(f"values must be an (H, W, num_fields) array of numbers: {e}") from None
    if v.ndim != 3:
        raise ValueError(f"values must have shape (H, W, num_fields), got {v.shape}")
    field = _count(field, "field")
    if not 0 <= field < 2 ** 31:
        raise ValueError(f"field must be in [0, {v.shape[2]}), got {field}")
    finite = v[np.isfinite(v)]
    tf = transfer.resolve(colormap, 1, (0.0, float(np.max(finite)) if finite.size else 1.0, 0.0, 1.0))[0]
    return _core.projection_colorize(v, field, tf, bool(log_scale))
