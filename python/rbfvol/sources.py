"""Scenes from the common sources: MDAnalysis, ASE, GADGET/SWIFT HDF5 (h5py),
and any file rbfvol_io reads. Atom radii come from the library's element tables
(element_radius); one field per element, ordered by atomic number (as
rbfvol_io's RBF_FIELD_ELEMENT), with field_names holding the symbols."""
import os

import numpy as np

from . import _core
from .elements import atomic_number, element_radius, element_symbol
from .scene import Scene

_RADIUS_MODES = {"auto": 0, "covalent": 1, "vdw": 2, "constant": 3, "column": 4, "smoothing": 5}
_VALUE_MODES = {"constant": 0, "column": 1, "mass": 2, "density": 3, "mass-density": 4}
_FIELD_MODES = {"one": 0, "element": 1, "type": 2}
_FORMATS = {"auto": 0, "xyz": 1, "pdb": 2, "lammps": 3, "hdf5": 4, "npy": 5, "gro": 6,
            "lammps-data": 7, "dcd": 8, "poscar": 9, "xdatcar": 10, "trr": 11, "xtc": 12,
            "raw": 13, "netcdf": 14, "mmcif": 15}
# A column or side file given without its mode implies the mode, as rbfrender's
# --radius-column, --value-column, --npy-values, --npy-radii and --npy-fields do.
_IMPLIED_MODES = (("radius_column", "radius_mode", "column"), ("npy_radii", "radius_mode", "column"),
                  ("value_column", "value_mode", "column"), ("npy_values", "value_mode", "column"),
                  ("npy_fields", "field_mode", "type"))
_DEFAULT_MODES = {"radius_mode": "auto", "value_mode": "constant", "field_mode": "one"}


def _atoms_scene(positions, numbers, radius, radius_scale, by_element, value, **scene_kw):
    numbers = np.asarray(numbers, dtype=np.int64)
    present = np.unique(numbers)
    if isinstance(radius, str):
        table = np.array([element_radius(int(z), radius) for z in present])
        radii = table[np.searchsorted(present, numbers)] * radius_scale
    else:
        radii = float(radius) * radius_scale
    if by_element:
        fields = np.searchsorted(present, numbers)
        names = [element_symbol(int(z)) for z in present]
        return Scene(positions, radii=radii, values=value, fields=fields,
                     num_fields=len(present), field_names=names, **scene_kw)
    return Scene(positions, radii=radii, values=value, field_names=["all"], **scene_kw)


def _mda_numbers(atoms):
    """Atomic numbers of an AtomGroup: its elements if the topology has them,
    else the atom names' leading letters (two, then one, as PDB writers put them)."""
    symbols = None
    try:
        symbols = atoms.elements
    except (AttributeError, Exception):  # NoDataError when the topology has no elements
        symbols = None
    if symbols is not None and all(str(s).strip() for s in symbols):
        z = np.array([atomic_number(s) for s in symbols])
        if np.all(z > 0):
            return z
    out = []
    for name in atoms.names:
        letters = "".join(c for c in str(name) if c.isalpha())
        z = atomic_number(letters[:1]) if letters else 0
        if not z and len(letters) >= 2:
            z = atomic_number(letters[:2])
        if not z:
            raise ValueError(f"cannot tell the element of atom name {name!r}; give the topology elements")
        out.append(z)
    return np.array(out)


def from_mdanalysis(obj, radius="covalent", radius_scale=1.0, by_element=True, value=1.0, **scene_kw):
    """A Scene from an MDAnalysis Universe or AtomGroup at its current frame.
    radius: "covalent", "vdw" (the library's tables, angstrom) or a number."""
    atoms = obj.atoms
    return _atoms_scene(atoms.positions, _mda_numbers(atoms), radius, radius_scale, by_element,
                        value, **scene_kw)


def from_ase(atoms, radius="covalent", radius_scale=1.0, by_element=True, value=1.0, **scene_kw):
    """A Scene from an ase.Atoms (positions in angstrom, atomic numbers)."""
    return _atoms_scene(atoms.get_positions(), atoms.get_atomic_numbers(), radius, radius_scale,
                        by_element, value, **scene_kw)


def from_hdf5(snapshot, part_type=0, value=None, smoothing_factor=None, *, value_mode=None,
              value_column=None, **scene_kw):
    """A Scene from a GADGET/AREPO/SWIFT HDF5 snapshot (a path or an open h5py.File):
    PartType<part_type>/Coordinates; radius = SmoothingLength times the kernel
    factor (SWIFT files, which have /HydroScheme: RBF_SMOOTHING_FACTOR_SWIFT = 0.5;
    others RBF_SMOOTHING_FACTOR_GADGET = 0.27386, the library's constants).
    Values as rbfrender's --value-mode: value_mode "constant" (value, default 1.0),
    "column" (the dataset value_column), "mass" (Masses, or Header/MassTable),
    "density" (Density) or "mass-density" (Masses / ((2 pi)^(3/2) r^3), r the
    radius); without one, "density" when the group has a Density dataset, else
    "constant" (rbfrender's default). value: the constant; the older
    value="mass" | "density" | "mass-density" still names the mode."""
    import h5py
    if isinstance(value, str):  # the older spelling: value="mass" names the mode
        if value_mode is not None and value_mode != value:
            raise ValueError(f"from_hdf5(): value={value!r} and value_mode={value_mode!r} disagree")
        value_mode, value = value, None
    if value_column is not None and value_mode is None:
        value_mode = "column"  # as rbfrender's --value-column
    if value_mode is not None and value_mode not in _VALUE_MODES:
        raise ValueError(f"from_hdf5(): value_mode must be one of {', '.join(_VALUE_MODES)}, "
                         f"got {value_mode!r}")
    if value_mode == "column" and not isinstance(value_column, str):
        raise TypeError(f"from_hdf5(): value_mode 'column' needs value_column, a dataset name, "
                        f"got {type(value_column).__name__}")
    if value is not None and (isinstance(value, bool) or not isinstance(value, (int, float, np.number))):
        raise TypeError(f"from_hdf5(): value must be a number (the constant value), "
                        f"got {type(value).__name__}")
    f = h5py.File(snapshot, "r") if not isinstance(snapshot, h5py.File) else snapshot
    try:
        group = f[f"PartType{int(part_type)}"]
        positions = group["Coordinates"][...]
        if smoothing_factor is None:
            smoothing_factor = (_core.SMOOTHING_FACTOR_SWIFT if "HydroScheme" in f
                                else _core.SMOOTHING_FACTOR_GADGET)
        radii = group["SmoothingLength"][...] * smoothing_factor if "SmoothingLength" in group else None
        if value_mode is None:
            value_mode = "density" if "Density" in group else "constant"
        if value_mode in ("mass", "mass-density"):
            if "Masses" in group:
                values = np.asarray(group["Masses"][...], dtype=np.float32)
            else:
                values = np.float32(f["Header"].attrs["MassTable"][int(part_type)])
            if value_mode == "mass-density":
                if radii is None:
                    raise ValueError("from_hdf5(): value_mode 'mass-density' needs radii "
                                     f"(PartType{int(part_type)}/SmoothingLength)")
                r = np.asarray(radii, dtype=np.float32).astype(np.float64)
                values = (values / ((2.0 * np.pi) ** 1.5 * r ** 3)).astype(np.float32)
        elif value_mode == "density":
            values = group["Density"][...]
        elif value_mode == "column":
            values = group[value_column][...]
        else:
            values = float(value) if value is not None else 1.0
    finally:
        if f is not snapshot:
            f.close()
    return Scene(positions, radii=radii, values=values, field_names=[f"PartType{part_type}"], **scene_kw)


def read_file(path, format="auto", radius_mode=None, value_mode=None, field_mode=None,
              **options):
    """A Scene from any file the C readers take (XYZ, PDB, LAMMPS dump, HDF5,
    .npy, GROMACS .gro, LAMMPS data, DCD, VASP POSCAR/XDATCAR, GROMACS TRR and
    XTC, AMBER NetCDF, PDBx/mmCIF, the tools' raw .rbfp; docs/formats.md), read by rbfvol_io itself, with
    every read option rbfrender takes.
    format: "auto" (by extension), "xyz", "pdb", "lammps", "hdf5", "npy", "gro",
    "lammps-data", "dcd", "poscar", "xdatcar", "trr", "xtc", "raw", "netcdf", "mmcif". Modes:
    radius_mode (default "auto"), value_mode ("constant"), field_mode ("one");
    radius_column or npy_radii given without radius_mode imply "column",
    value_column or npy_values "column", npy_fields field_mode "type" (as
    rbfrender's options). Options as rbf_read_options: radius, radius_scale,
    radius_column, smoothing_factor, value, value_column, unknown_element_ok,
    frame, hdf5_part_type, hdf5_coordinates, npy_values, npy_radii, npy_fields,
    max_particles, attribute_column (a per-particle column kept as the Scene's
    attribute, for render(attribute_colormap=...)), select (keep only the atoms a
    selection such as "protein and not name H*" selects; docs/selections.md),
    keep_virtual_sites (keep TIP4P/TIP5P M, MW, LP sites, dropped by default),
    topology (a PSF or PRMTOP naming the atoms of a coordinates-only trajectory
    such as a DCD: elements, residues, charges; docs/formats.md, "Topologies"),
    wrap (True: the atoms wrapped into the file's periodic cell, as ASE's
    atoms.wrap()), replicate ((NA, NB, NC) images of the cell, in ASE's
    atoms.repeat order; after select and wrap); a file without a cell raises
    RbfError naming the option (docs/formats.md, "Periodic cells").
    Reader errors raise RbfError with file and line."""
    opts = dict(options)
    given = {"radius_mode": radius_mode, "value_mode": value_mode, "field_mode": field_mode}
    for option, mode, implied in _IMPLIED_MODES:
        if given[mode] is None and opts.get(option) is not None:
            given[mode] = implied
    radius_mode, value_mode, field_mode = (given[k] if given[k] is not None else _DEFAULT_MODES[k]
                                           for k in ("radius_mode", "value_mode", "field_mode"))
    for key, table, given in (("format", _FORMATS, format), ("radius_mode", _RADIUS_MODES, radius_mode),
                              ("value_mode", _VALUE_MODES, value_mode),
                              ("field_mode", _FIELD_MODES, field_mode)):
        if not isinstance(given, str) or given not in table:
            raise ValueError(f"read_file(): {key} must be one of {', '.join(table)}, got {given!r}")
        opts[key] = table[given]
    if not isinstance(path, (str, bytes)) and not hasattr(path, "__fspath__"):
        raise TypeError(f"read_file(): path must be a file name, got {type(path).__name__}")
    d = _core.read_particles(os.fsdecode(path), opts)
    return Scene(d["positions"], radii=d["radii"], values=d["values"], fields=d["fields"],
                 attribute=d["attribute"], num_fields=d["num_fields"], field_names=d["field_names"])
