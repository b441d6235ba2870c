"""Reading a run folder: `open_run(DIR)`.

Every table is a `Table`: numpy arrays by column name, a `units` dict (SI; "1"
for a pure number) and, when pandas is installed, `.dataframe`. The units come
from the column headers when these carry them ("x [m]" or "x (m)"), else from
what each column is known to be (the probe kinds in the run's scene.pbtxt,
the fixed columns of each file).
"""
import csv
import glob
import json
import math
import os
import re

import numpy as np

from . import vtk_xml

# Units of the columns whose meaning is fixed, by file.
_PROBE_FIXED = {"step": "1", "t": "s", "T": "1"}
_PROBE_KIND_UNITS = {
    "FRONT_POSITION": "m", "WATER_DEPTH": "m", "TOTAL_MASS": "kg/m", "MAX_VELOCITY": "m/s",
}
_DERIVED_SUFFIX_UNITS = {"_Z": "1", "_H": "1", "_mach": "1"}
_GRAIN_PROBE_UNITS = {
    "grains_front": "m", "grains_kinetic_energy": "J/m", "grains_mean_vx": "m/s",
    "grains_mean_vy": "m/s",
}
_GRAIN_STATE_UNITS = {
    "frame": "1", "step": "1", "t": "s", "T": "1", "id": "1", "x": "m", "y": "m", "r": "m",
    "radius": "m", "vx": "m/s", "vy": "m/s", "omega": "rad/s", "angle": "rad",
    "angular_velocity": "rad/s", "contact_force": "N/m",
}
_PROFILE_UNITS = {"x": "m", "h": "m", "height": "m"}
FIELD_UNITS = {
    "fill_fraction": "1", "cell_type": "code", "velocity": "m/s", "pressure": "Pa",
    "density": "kg/m^3", "depth": "m",
}
# The fluid's cell_type codes (the free-surface LBM's cell kinds).
CELL_TYPES = {0: "gas", 1: "interface", 2: "fluid", 3: "obstacle", 4: "grain"}

_UNIT_IN_HEADER = re.compile(r"^\s*(.*?)\s*[\[(]([^\])]*)[\])]\s*$")


class Table:
    """Columns of numbers: `table["x"]` is a numpy array, `table.units["x"]`
    its unit, `table.columns` the names in file order, `len(table)` the rows.
    Built from (name, array) pairs."""

    def __init__(self, columns, units, path=None, **attributes):
        columns = list(columns)
        self.columns = [name for name, _ in columns]
        self._data = dict(columns)
        self.units = dict(units)
        self.path = path
        for key, value in attributes.items():
            setattr(self, key, value)

    def __getitem__(self, name):
        try:
            return self._data[name]
        except KeyError:
            raise KeyError(f"{name!r} is not a column of {self.path or 'this table'} "
                           f"(columns: {', '.join(self.columns)})") from None

    def __contains__(self, name):
        return name in self._data

    def __iter__(self):
        return iter(self.columns)

    def __len__(self):
        return len(self._data[self.columns[0]]) if self.columns else 0

    def items(self):
        return ((name, self._data[name]) for name in self.columns)

    def as_lists(self):
        """name -> list of floats, for code written for csv.DictReader rows."""
        return {c: [float(v) for v in self._data[c]] for c in self.columns}

    def as_array(self):
        """All columns as one 2D float array (rows, columns)."""
        return np.column_stack([self._data[c].astype(float) for c in self.columns])

    @property
    def dataframe(self):
        """The table as a pandas DataFrame (units in `.attrs["units"]`);
        ImportError when pandas is not installed."""
        import pandas
        frame = pandas.DataFrame({c: self._data[c] for c in self.columns})
        frame.attrs["units"] = dict(self.units)
        return frame

    def __repr__(self):
        cols = ", ".join(f"{c} [{self.units.get(c, '?')}]" for c in self.columns)
        return f"Table({len(self)} rows: {cols})"


def _number_column(values):
    """Integers stay integers (ids, steps); everything else is float."""
    try:
        if all(re.fullmatch(r"[+-]?\d+", v) for v in values) and values:
            return np.array([int(v) for v in values], dtype=np.int64)
        return np.array([float(v) for v in values], dtype=float)
    except ValueError:
        return np.array(values, dtype=object)


def read_csv(path, known_units=None, unit_of=None):
    """A CSV file of numbers with a header line: a Table. Lines starting with
    '#' (comments, such as units or a description) are skipped."""
    with open(path, newline="") as stream:
        lines = [line for line in stream if line.strip() and not line.startswith("#")]
    rows = list(csv.reader(lines))
    if not rows:
        raise ValueError(f"{path}: empty (no header line)")
    header, body = rows[0], rows[1:]
    names, units = [], {}
    for cell in header:
        match = _UNIT_IN_HEADER.match(cell)
        name = match.group(1) if match else cell.strip()
        names.append(name)
        if match:
            units[name] = match.group(2)
        elif known_units and name in known_units:
            units[name] = known_units[name]
        elif unit_of is not None and unit_of(name) is not None:
            units[name] = unit_of(name)
    for number, row in enumerate(body, start=2):
        if len(row) != len(names):
            raise ValueError(f"{path}: line {number}: {len(row)} fields, the header has "
                             f"{len(names)}")
    columns = [(name, _number_column([row[i] for row in body])) for i, name in enumerate(names)]
    return Table(columns, units, path=path)


def _typed(value):
    """A number written as a string ("420", "1e-3") becomes a number, so that
    summaries written before they were typed read the same."""
    if isinstance(value, dict):
        return {k: _typed(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_typed(v) for v in value]
    if isinstance(value, str):
        if re.fullmatch(r"[+-]?\d+", value):
            return int(value)
        try:
            number = float(value)
            if value.strip().lower() not in ("nan", "inf", "-inf", "infinity"):
                return number
        except ValueError:
            pass
        if value in ("true", "false"):
            return value == "true"
    return value


def _probe_kinds(scene_text):
    """probe name -> kind, from a scene.pbtxt (the run's scene as run)."""
    kinds = {}
    for block in re.finditer(r"probes\s*\{([^}]*)\}", scene_text):
        name = re.search(r'name:\s*"([^"]*)"', block.group(1))
        kind = re.search(r"kind:\s*([A-Z_]+)", block.group(1))
        if name and kind:
            kinds[name.group(1)] = kind.group(1)
    return kinds


def _time_of_label(label):
    """'T0.5' -> ('T', 0.5); 't0.25s' -> ('t', 0.25)."""
    match = re.fullmatch(r"T([-+0-9.eE]+)", label)
    if match:
        return "T", float(match.group(1))
    match = re.fullmatch(r"t([-+0-9.eE]+)s", label)
    if match:
        return "t", float(match.group(1))
    return None, math.nan


class Frame:
    """One output frame: its time `t` (s) and `T` (t sqrt(g/h0)), its `step`
    when known, and `data` (a Table for grains, a dict of arrays for fields)."""

    def __init__(self, t, T, step, data, path=None, **extra):
        self.t, self.T, self.step, self.data, self.path = t, T, step, data, path
        for key, value in extra.items():
            setattr(self, key, value)

    def __repr__(self):
        return f"Frame(t={self.t:g} s, T={self.T:g}, step={self.step}, {self.path or ''})"


class Run:
    """A run folder, read lazily: each attribute reads its file the first
    time it is asked for. Missing outputs are None (or empty)."""

    def __init__(self, folder):
        if not os.path.isdir(folder):
            raise FileNotFoundError(f"{folder}: not a run folder (no such folder)")
        self.folder = os.path.abspath(folder)
        self._cache = {}

    def _path(self, *parts):
        return os.path.join(self.folder, *parts)

    def _cached(self, key, make):
        if key not in self._cache:
            self._cache[key] = make()
        return self._cache[key]

    # -- summary and scene ---------------------------------------------------
    @property
    def summary(self):
        """summary.json as a dict, numbers as numbers."""
        def load():
            path = self._path("summary.json")
            if not os.path.isfile(path):
                return None
            with open(path) as stream:
                return _typed(json.load(stream))
        return self._cached("summary", load)

    @property
    def status(self):
        return (self.summary or {}).get("status")

    @property
    def scene_text(self):
        path = self._path("scene.pbtxt")
        return open(path).read() if os.path.isfile(path) else ""

    @property
    def reference_time(self):
        """sqrt(h0/g) in s: T = t / reference_time."""
        value = (self.summary or {}).get("reference_time_s")
        return float(value) if isinstance(value, (int, float)) else math.nan

    # -- tables --------------------------------------------------------------
    def _probe_unit(self, kinds):
        def unit_of(name):
            if name in _GRAIN_PROBE_UNITS:
                return _GRAIN_PROBE_UNITS[name]
            if name in kinds:
                return _PROBE_KIND_UNITS.get(kinds[name])
            for suffix, unit in _DERIVED_SUFFIX_UNITS.items():
                if name.endswith(suffix) and name[: -len(suffix)] in kinds:
                    return unit
            return None
        return unit_of

    @property
    def probes(self):
        """probes.csv: step, t (s), T, then one column per probe."""
        def load():
            path = self._path("probes.csv")
            if not os.path.isfile(path):
                return None
            kinds = _probe_kinds(self.scene_text)
            return read_csv(path, _PROBE_FIXED, self._probe_unit(kinds))
        return self._cached("probes", load)

    def _labelled_tables(self, pattern, units):
        out = {}
        files = glob.glob(self._path("profiles", pattern))
        prefix, suffix = pattern.split("*")
        tables = []
        for path in files:
            label = os.path.basename(path)[len(prefix): -len(suffix)]
            kind, value = _time_of_label(label)
            t = value if kind == "t" else value * self.reference_time
            T = value if kind == "T" else value / self.reference_time
            tables.append((t if not math.isnan(t) else T, label, path, t, T))
        for _, label, path, t, T in sorted(tables, key=lambda x: (math.isnan(x[0]), x[0])):
            table = read_csv(path, units)
            table.label, table.t, table.T = label, t, T
            out[label] = table
        return out

    @property
    def profiles(self):
        """The free-surface profiles by time label ('T0.5', 't0.2s'), in time
        order: Tables of x (m) and h (m), each with .t (s), .T and .label."""
        return self._cached("profiles",
                            lambda: self._labelled_tables("surface_*.csv", _PROFILE_UNITS))

    @property
    def deposit_profiles(self):
        """Dry scenes: the deposit's profiles at the profile times."""
        return self._cached("deposits",
                            lambda: self._labelled_tables("deposit_*.csv", _PROFILE_UNITS))

    def _optional_csv(self, name, units):
        path = self._path(name)
        return read_csv(path, units) if os.path.isfile(path) else None

    @property
    def final_state(self):
        """Grain scenes: the grains at the end (id, x, y, r, vx, vy, omega)."""
        return self._cached("final", lambda: self._optional_csv("final_state.csv",
                                                                 _GRAIN_STATE_UNITS))

    @property
    def deposit_profile(self):
        """Dry scenes: the final deposit's height over x."""
        return self._cached("deposit", lambda: self._optional_csv("deposit_profile.csv",
                                                                   _PROFILE_UNITS))

    # -- frames --------------------------------------------------------------
    def _collection(self, name):
        path = self._path(name)
        return vtk_xml.read_collection(path) if os.path.isfile(path) else []

    def _step_of(self, path):
        match = re.search(r"_(\d+)\.vt[ip]$", path)
        return int(match.group(1)) if match else None

    @property
    def grain_frames(self):
        """The grains at every output frame, in time order: Frames whose data
        is a Table (id, x, y, r, vx, vy, omega, ...). From the grains CSV
        when the run wrote one, else from the .vtp frames."""
        return self._cached("grain_frames", self._read_grain_frames)

    def _read_grain_frames(self):
        for name in ("grains.csv", "grain_frames.csv", "grain_states.csv"):
            path = self._path(name)
            if os.path.isfile(path):
                return self._grain_frames_from_csv(path)
        frames = []
        for t, path in self._collection("grains.pvd"):
            poly = vtk_xml.read_poly_data(path)
            data = poly["point_data"]
            count = len(poly["points"])
            columns = [("id", data.get("id", np.arange(count)).astype(np.int64)),
                       ("x", poly["points"][:, 0].copy()), ("y", poly["points"][:, 1].copy())]
            if "radius" in data:
                columns.append(("r", data["radius"]))
            if "velocity" in data:
                columns += [("vx", data["velocity"][:, 0].copy()),
                            ("vy", data["velocity"][:, 1].copy())]
            if "angular_velocity" in data:
                columns.append(("omega", data["angular_velocity"]))
            for extra in ("angle", "contact_force"):
                if extra in data:
                    columns.append((extra, data[extra]))
            table = Table(columns, {c: _GRAIN_STATE_UNITS.get(c, "?") for c, _ in columns},
                          path=path)
            frames.append(Frame(t, t / self.reference_time, self._step_of(path), table, path))
        return frames

    def _grain_frames_from_csv(self, path):
        table = read_csv(path, _GRAIN_STATE_UNITS)
        key = next((k for k in ("frame", "step", "t") if k in table), None)
        if key is None:
            raise ValueError(f"{path}: no frame, step or t column to group the rows by")
        keys = table[key]
        frames = []
        for value in sorted(set(keys.tolist())):
            rows = keys == value
            # One name for the radius whatever the source: "r", as in
            # final_state.csv and the .vtp frames' reading above.
            columns = [("r" if c == "radius" else c, table[c][rows]) for c in table.columns]
            units = {("r" if c == "radius" else c): u for c, u in table.units.items()}
            part = Table(columns, units, path=path)
            t = float(part["t"][0]) if "t" in part else math.nan
            T = float(part["T"][0]) if "T" in part else t / self.reference_time
            step = int(part["step"][0]) if "step" in part else None
            frames.append(Frame(t, T, step, part, path))
        return frames

    @property
    def field_frames(self):
        """The fluid's .vti frames, in time order: Frames whose `data` is read
        on first use (a dict: 'cell_data' name -> array shaped (ny, nx[, 3]),
        'origin', 'spacing', 'field_data'), with `units` per array."""
        def load():
            frames = []
            for t, path in self._collection("fluid.pvd"):
                frames.append(_FieldFrame(t, t / self.reference_time, self._step_of(path), path,
                                          self._field_reader))
            return frames
        return self._cached("field_frames", load)

    # Set by open_run: the minimal reader, or VTK's.
    _field_reader = staticmethod(vtk_xml.read_image_data)

    @property
    def fields(self):
        """Shorthand: the field frames' data, loaded (a list of dicts)."""
        return [frame.data for frame in self.field_frames]

    def outputs(self):
        """The files and folders of the run, relative to it."""
        out = []
        for base, _, names in os.walk(self.folder):
            out += [os.path.relpath(os.path.join(base, n), self.folder) for n in names]
        return sorted(out)

    def __repr__(self):
        return f"Run({self.folder!r}, status={self.status!r})"


class _FieldFrame(Frame):
    def __init__(self, t, T, step, path, reader):
        super().__init__(t, T, step, None, path)
        self._reader = reader
        self.units = FIELD_UNITS

    @property
    def data(self):
        if self._data is None:
            self._data = self._reader(self.path)
        return self._data

    @data.setter
    def data(self, value):
        self._data = value

    def __getitem__(self, name):
        """A cell array by name: frame['velocity'] (ny, nx, 3)."""
        return self.data["cell_data"][name]


def _read_image_data_vtk(path):
    """The same dict as vtk_xml.read_image_data, through VTK's reader."""
    from vtkmodules.util.numpy_support import vtk_to_numpy
    from vtkmodules.vtkIOXML import vtkXMLImageDataReader
    reader = vtkXMLImageDataReader()
    reader.SetFileName(path)
    reader.Update()
    image = reader.GetOutput()
    x0, x1, y0, y1, _, _ = image.GetExtent()
    nx, ny = x1 - x0, y1 - y0

    def arrays(data, cx, cy):
        out = {}
        for i in range(data.GetNumberOfArrays()):
            values = vtk_to_numpy(data.GetArray(i))
            out[data.GetArrayName(i)] = values.reshape((cy, cx) + values.shape[1:])
        return out

    return {
        "origin": list(image.GetOrigin()), "spacing": list(image.GetSpacing()),
        "shape": (ny, nx),
        "cell_data": arrays(image.GetCellData(), nx, ny),
        "point_data": arrays(image.GetPointData(), nx + 1, ny + 1),
        "field_data": {},
    }


def open_run(folder, use_vtk=False):
    """The run in `folder` (a Run). use_vtk=True reads the fields with VTK
    (Debian's python3-paraview or python3-vtk9) instead of the built-in reader."""
    run = Run(folder)
    if use_vtk:
        run._field_reader = _read_image_data_vtk
    return run
