"""Transfer functions: piecewise-linear RGBA over field values, one per field.

A is the extinction per unit length (times the render's opacity_scale), as in
rbf_tfn. Rows are (x, r, g, b, a) with x strictly increasing; the library
checks them when rendering (RbfError RBF_ERR_BAD_TRANSFER_FUNCTION).

Colour spaces: r, g, b in a TransferFunction are linear light, as the renderer
needs. Colours defined in sRGB (matplotlib's maps, the library's tables, a
colour given to constant_color) are decoded with srgb_to_linear when the
TransferFunction is made; save_png / to_srgb8 encode once at output."""
import numpy as np

from . import _core

# Per-element colours, one constant colour per field from its element name
# (Scene.render(transfer_functions="cpk"), as rbfrender's --colormap cpk).
CPK = "cpk"


def _number(v, what):
    if isinstance(v, bool) or not isinstance(v, (int, float, np.integer, np.floating)):
        raise TypeError(f"{what} must be a number, got {type(v).__name__}")
    return float(v)


class TransferFunction:
    """Control points as an (M, 5) float32 array of rows x, r, g, b, a."""

    def __init__(self, points):
        if points is None or isinstance(points, (str, bytes, dict)):
            raise TypeError("a transfer function must be a TransferFunction, a colour-map name, a "
                            f"matplotlib Colormap or an (M, 5) array, got {type(points).__name__}")
        try:
            p = np.ascontiguousarray(points, dtype=np.float32)
        except (TypeError, ValueError) as e:
            raise TypeError(f"transfer function points must be an (M, 5) array of numbers: {e}") from None
        if p.ndim != 2 or p.shape[1] != 5 or p.shape[0] < 2:
            raise ValueError(f"transfer function points must have shape (M >= 2, 5), got {p.shape}")
        self.points = p

    def __repr__(self):
        return f"TransferFunction({self.points.shape[0]} points, x in [{self.points[0, 0]:g}, {self.points[-1, 0]:g}])"


def srgb_to_linear(c):
    """sRGB values (IEC 61966-2-1; clamped to [0, 1]) as linear light: c / 12.92 up to
    0.04045, ((c + 0.055) / 1.055) ** 2.4 above."""
    c = np.clip(np.asarray(c, dtype=np.float64), 0.0, 1.0)
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def _library_maps():
    """The library's own colour maps (rbf_colormap_names), the one list of them."""
    return tuple(n.strip() for n in _core.colormap_names().split(","))


def colormap(name, v0=0.0, v1=1.0, a0=0.0, a1=1.0):
    """A named colour map over [v0, v1], opacity (extinction) rising linearly from
    a0 at v0 to a1 at v1. The library's own maps (viridis, inferno, heat, grey,
    cool, rainbow, diverging: rbf_colormap_names) come from rbfvol_io, as
    rbfrender's --colormap takes them; a ParaView JSON file is "path.json" or "path.json:MAP";
    any other name is looked up in matplotlib. "cpk" colours each field by its
    element, so it is given to Scene.render, which knows the fields' names."""
    if not isinstance(name, str):
        raise TypeError(f"colormap name must be a string, got {type(name).__name__}")
    v0, v1, a0, a1 = (_number(v, w) for v, w in ((v0, "v0"), (v1, "v1"), (a0, "a0"), (a1, "a1")))
    if name == CPK:
        raise ValueError("colour map 'cpk' colours each field by its element: give it to "
                         "Scene.render(transfer_functions='cpk') of a scene whose fields are elements")
    if name in _library_maps():
        return TransferFunction(_core.colormap_builtin(name, v0, v1, a0, a1))
    path, _, map_name = str(name).partition(".json")
    if _:
        return TransferFunction(_core.colormap_paraview(path + ".json", map_name.lstrip(":"),
                                                        v0, v1, a0, a1))
    return from_matplotlib(name, v0, v1, a0, a1)


def from_matplotlib(cmap, v0=0.0, v1=1.0, a0=0.0, a1=1.0, samples=None):
    """A matplotlib colormap (object or registered name) sampled at `samples`
    evenly spaced values over [v0, v1] (default: its own number of colours,
    cmap.N, so every colour it has is a control point); its sRGB colours are
    decoded to linear light, its own alpha is ignored and the opacity rises
    linearly from a0 to a1."""
    if isinstance(cmap, str):
        import matplotlib
        try:
            cmap = matplotlib.colormaps[cmap]
        except KeyError:
            raise ValueError(f"unknown colour map {cmap!r}: the library's are {', '.join(_library_maps())} "
                             f"and '{CPK}' (per element); a ParaView 'file.json[:MAP]'; or any "
                             "matplotlib colormap name") from None
    elif not callable(cmap):
        raise TypeError(f"colormap must be a name or a matplotlib Colormap, got {type(cmap).__name__}")
    s = np.linspace(0.0, 1.0, int(cmap.N if samples is None else samples))
    rgb = srgb_to_linear(np.asarray(cmap(s), dtype=np.float64)[:, :3])
    pts = np.empty((len(s), 5), dtype=np.float32)
    pts[:, 0] = v0 + s * (v1 - v0)
    pts[:, 1:4] = rgb
    pts[:, 4] = a0 + s * (a1 - a0)
    return TransferFunction(pts)


def constant_color(rgb, v0=0.0, v1=1.0, a0=0.0, a1=1.0):
    """One sRGB colour (as matplotlib and element_color give them; decoded to
    linear light), opacity rising linearly from a0 at v0 to a1 at v1
    (per-element colouring: one of these per field)."""
    r, g, b = (float(c) for c in srgb_to_linear([float(c) for c in rgb]))
    return TransferFunction([[v0, r, g, b, a0], [v1, r, g, b, a1]])


def _named(t):
    return t is None or isinstance(t, str) or (hasattr(t, "N") and callable(t))


def needs_range(tfs):
    """True if resolve() will span a range over some of tfs (names, Colormaps, None)."""
    return any(_named(t) for t in tfs) if isinstance(tfs, (list, tuple)) else _named(tfs)


def _cpk(names, m, span):
    """Field m's constant element colour for 'cpk' (names: the scene's field_names)."""
    from .elements import atomic_number, element_color
    name = names[m] if names is not None and m < len(names) else None
    if name is None or not atomic_number(name):
        raise ValueError(f"colour map 'cpk' colours fields by element, but field {m} is "
                         f"{name!r}, not an element (read the file with field_mode='element', "
                         "or give the colours yourself)")
    return constant_color(element_color(name), *span)


def resolve(tfs, num_fields, default_range, field_names=None):
    """The list of (M, 5) float32 arrays the core takes, one per field. tfs is a
    TransferFunction, a colour-map name, a matplotlib Colormap, an (M, 5) array,
    or a list of those (one per field; a single one is used for every field).
    Names and colormaps span default_range = (v0, v1, a0, a1), or a list of
    num_fields such tuples (field m spans the m-th)."""
    if isinstance(default_range, list):
        if len(default_range) != num_fields:
            raise ValueError(f"{len(default_range)} ranges for a scene with {num_fields} fields")
        per_field = default_range
    else:
        per_field = [default_range] * num_fields
    if tfs is None:
        tfs = "viridis"
    if not isinstance(tfs, (list, tuple)):
        tfs = [tfs] * num_fields
    if len(tfs) != num_fields:
        raise ValueError(f"{len(tfs)} transfer functions for a scene with {num_fields} fields")
    out = []
    for t, span in zip(tfs, per_field):
        if isinstance(t, str) and t == CPK:
            t = _cpk(field_names, len(out), span)
        elif isinstance(t, str):
            t = colormap(t, *span)
        elif hasattr(t, "N") and callable(t):  # a matplotlib Colormap
            t = from_matplotlib(t, *span)
        elif not isinstance(t, TransferFunction):
            t = TransferFunction(t)
        out.append(t.points)
    return out
