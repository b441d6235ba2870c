#!/usr/bin/env bash
# A run's ParaView files open in VTK (its Python modules, from Debian's
# python3-paraview: an independent reader of the format): the .vti frames
# hold the fluid's cell arrays and the fill fraction at the points, the
# .vtp frames the grains; every frame's FieldData gives its time (TIME, T), step, scene and the unit of every
# array; the .pvd series list each frame with the time the frame carries;
# the frames are zlib-compressed and, appended data included, well-formed
# XML (raw binary appended data is not, and Debian 12's current expat makes
# VTK refuse it); grains.csv holds the same grain states as the .vtp
# frames, and every CSV starts with its units line.
set -u
source "$(dirname "$0")/cosim_common.bash"

out="$work/run"
if ! "$launcher" run "$root/scenes/settling/settling_grain.pbtxt" "${paraview_run[@]}" \
  --in-process --quiet --out "$out" >"$work/run.out" 2>"$work/run.err"; then
  fail "the run failed: $(tail -3 "$work/run.err")"
  exit 1
fi

/usr/bin/python3 - "$out" <<'PY' && pass "fields, units, times and grains read back with VTK" || fail "VTK check"
import csv, json, math, os, sys
import xml.etree.ElementTree as ET
from vtkmodules.vtkIOXML import vtkXMLImageDataReader, vtkXMLPolyDataReader
from vtkmodules.util.numpy_support import vtk_to_numpy
import numpy as np

run = sys.argv[1]
summary = json.load(open(os.path.join(run, "summary.json")))
reference_time = summary["reference_time_s"]
lattice = summary["lattice"]

def field_data(data):
    fd = data.GetFieldData()
    out = {}
    for i in range(fd.GetNumberOfArrays()):
        a = fd.GetAbstractArray(i)
        if a.IsA("vtkStringArray"):
            out[a.GetName()] = [a.GetValue(k) for k in range(a.GetNumberOfValues())]
        else:
            out[a.GetName()] = [a.GetTuple1(k) for k in range(a.GetNumberOfTuples())]
    return out

def series(pvd):
    root = ET.parse(os.path.join(run, pvd)).getroot()
    return [(float(d.get("timestep")), d.get("file")) for d in root.iter("DataSet")]

def check_stamp(fd, time, arrays):
    assert fd["TIME"] == [time], (fd["TIME"], time)
    assert fd["TimeValue"] == [time], fd["TimeValue"]
    assert math.isclose(fd["T"][0], time / reference_time, rel_tol=1e-12), (fd["T"], time)
    assert fd["scene"] == ["settling_grain"], fd["scene"]
    step = fd["step"][0]
    assert step == round(time / summary["dt_s"]), (step, time)
    units = dict(u.split("=", 1) for u in fd["units"])
    for name in ["TIME", "T", "step"] + arrays:
        assert name in units, (name, units)
    return step, units

fluid = series("fluid.pvd")
assert len(fluid) == 3, fluid  # t = 0, 0.01 s and the end, 0.02 s
assert [t for t, _ in fluid] == sorted(t for t, _ in fluid)
assert math.isclose(fluid[-1][0], summary["t_end_s"], rel_tol=1e-12)
nx, ny = lattice["nx"], lattice["ny"]
for time, name in fluid:
    path = os.path.join(run, name)
    head = open(path, "rb").read(400).decode("latin-1")
    assert 'compressor="vtkZLibDataCompressor"' in head and 'header_type="UInt64"' in head, head
    ET.parse(path)  # the whole file, appended section included, is XML
    r = vtkXMLImageDataReader()
    r.SetFileName(path)
    r.Update()
    image = r.GetOutput()
    assert image.GetDimensions() == (nx + 1, ny + 1, 1), image.GetDimensions()
    assert math.isclose(image.GetSpacing()[0], lattice["dx_m"], rel_tol=1e-12)
    cells, points = image.GetCellData(), image.GetPointData()
    fill = vtk_to_numpy(cells.GetArray("fill_fraction"))
    types = vtk_to_numpy(cells.GetArray("cell_type"))
    velocity = vtk_to_numpy(cells.GetArray("velocity"))
    pressure = vtk_to_numpy(cells.GetArray("pressure"))
    corner = vtk_to_numpy(points.GetArray("fill_fraction"))
    assert fill.shape == (nx * ny,) and types.shape == (nx * ny,), (fill.shape, types.shape)
    assert velocity.shape == (nx * ny, 3) and pressure.shape == (nx * ny,)
    assert corner.shape == ((nx + 1) * (ny + 1),), corner.shape
    assert 0 <= fill.min() and fill.max() <= 1 + 1e-12, (fill.min(), fill.max())
    assert set(np.unique(types)) <= {0, 1, 2, 3, 4}, np.unique(types)
    assert {0, 1, 2, 4} <= set(np.unique(types)), np.unique(types)  # gas, surface, water, grains
    assert np.all(np.isfinite(velocity)) and np.all(velocity[:, 2] == 0)
    assert np.all(np.isfinite(pressure))
    # Still water below the surface: the gauge pressure grows with depth.
    column = pressure.reshape(ny, nx)[:, nx // 4]
    liquid = types.reshape(ny, nx)[:, nx // 4] == 2
    assert column[liquid][0] > column[liquid][-1] > -50, column[liquid][[0, -1]]
    # The corner fill: 1 deep in the water, 0 high in the air, a crossing of
    # 0.5 in every column (the surface contour).
    grid = corner.reshape(ny + 1, nx + 1)
    assert np.all(grid[1, :] == 1) and np.all(grid[-1, :] == 0)
    crossings = ((grid[:-1] >= 0.5) & (grid[1:] < 0.5)).sum(axis=0)
    assert np.all(crossings >= 1), crossings
    step, units = check_stamp(field_data(image), time,
                              ["fill_fraction", "cell_type", "velocity", "pressure"])
    assert units["velocity"] == "m/s" and units["pressure"].startswith("Pa"), units
    assert units["fill_fraction"] == "1", units
    assert name == "fields/fluid_%08d.vti" % step, (name, step)

grains = series("grains.pvd")
assert [t for t, _ in grains] == [t for t, _ in fluid], (grains, fluid)
rows = list(csv.DictReader(l for l in open(os.path.join(run, "grains.csv")) if not l.startswith("#")))
first = open(os.path.join(run, "grains.csv")).readline()
assert first == ("# units: step=1,t=s,T=1,id=1,x=m,y=m,angle=rad,vx=m/s,vy=m/s,omega=rad/s,"
                 "radius=m\n"), first
assert len(rows) == 2 * len(grains), len(rows)
for k, (time, name) in enumerate(grains):
    r = vtkXMLPolyDataReader()
    ET.parse(os.path.join(run, name))  # XML, as the fluid frames
    r.SetFileName(os.path.join(run, name))
    r.Update()
    poly = r.GetOutput()
    assert poly.GetNumberOfPoints() == 2 and poly.GetNumberOfVerts() == 2
    points = vtk_to_numpy(poly.GetPoints().GetData())
    radius = vtk_to_numpy(poly.GetPointData().GetArray("radius"))
    velocity = vtk_to_numpy(poly.GetPointData().GetArray("velocity"))
    assert np.all(radius == 0.0005), radius
    step, units = check_stamp(field_data(poly), time,
                              ["radius", "velocity", "angular_velocity", "angle", "id"])
    assert units["radius"] == "m" and units["angular_velocity"] == "rad/s", units
    frame = rows[2 * k: 2 * k + 2]
    for i, row in enumerate(frame):
        assert int(row["step"]) == step and float(row["t"]) == time, (row, step, time)
        assert float(row["x"]) == points[i, 0] and float(row["y"]) == points[i, 1], (row, points)
        assert float(row["vy"]) == velocity[i, 1] and float(row["radius"]) == radius[i]
# The grains sink.
assert float(rows[-1]["y"]) < float(rows[1]["y"]), (rows[1]["y"], rows[-1]["y"])

# Every CSV of the run: the units line, then a header with the same columns.
for folder, _, files in os.walk(run):
    for f in files:
        if f.endswith(".csv"):
            lines = open(os.path.join(folder, f)).read().splitlines()
            assert lines[0].startswith("# units: "), (f, lines[0])
            names = [c.split("=", 1)[0] for c in lines[0][len("# units: "):].split(",")]
            assert names == lines[1].split(","), (f, names, lines[1])
# summary.json: numbers as numbers, provenance.
assert isinstance(summary["fluid"]["nx"], int) and summary["fluid"]["nx"] == nx, summary["fluid"]
assert isinstance(summary["grains"]["grains"], int), summary["grains"]
assert isinstance(summary["grains"]["dem_step_s"], float), summary["grains"]
p = summary["provenance"]
assert p["version"] and p["git_commit"] and p["host"] and p["date"].endswith("Z"), p
assert any(a == "--in-process" for a in p["command_line"]), p["command_line"]
PY

echo "$failures failed"
[ "$failures" -eq 0 ]
