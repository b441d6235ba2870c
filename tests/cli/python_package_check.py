"""Checks cosim.open_run on two fresh runs (a short dam break with field
frames, a short dry collapse with grain frames): columns, units and shapes
against what the run folder holds. Run by python_package.sh, with the package
from PYTHONPATH or installed; prints where cosim was imported from.

usage: python_package_check.py WET_RUN DRY_RUN
"""
import csv
import math
import os
import sys

import numpy as np

import cosim

failures = []


def check(condition, what):
    if not condition:
        failures.append(what)
        print("FAIL", what)


def csv_rows(path):
    with open(path) as stream:
        rows = [r for r in csv.reader(l for l in stream if not l.startswith("#"))]
    return rows[0], rows[1:]


def check_wet(folder):
    run = cosim.open_run(folder)
    summary = run.summary
    check(summary["status"] == "completed", f"wet: status {summary['status']}")
    nx, ny = int(summary["lattice"]["nx"]), int(summary["lattice"]["ny"])
    check(isinstance(summary["lattice"]["nx"], int), "wet: summary numbers typed")

    probes = run.probes
    header, rows = csv_rows(os.path.join(folder, "probes.csv"))
    names = [h.split(" [")[0].split(" (")[0] for h in header]
    check(probes.columns == names, f"wet: probe columns {probes.columns} != {names}")
    expected_units = {"step": "1", "t": "s", "T": "1", "front": "m", "front_Z": "1",
                      "column": "m", "column_H": "1", "mass": "kg/m", "vmax": "m/s",
                      "vmax_mach": "1"}
    for name, unit in expected_units.items():
        check(probes.units.get(name) == unit,
              f"wet: probes unit of {name}: {probes.units.get(name)!r}, expected {unit!r}")
    check(len(probes) == len(rows), f"wet: {len(probes)} probe rows, the file has {len(rows)}")
    check(probes["step"].dtype.kind == "i", "wet: step is an integer column")
    for name in probes.columns:
        check(probes[name].shape == (len(rows),), f"wet: probes[{name}] shape")
    T = probes["t"] / run.reference_time
    check(np.allclose(T, probes["T"], rtol=1e-9, atol=1e-12), "wet: T = t / sqrt(h0/g)")
    check(abs(probes["front"][0] - float(rows[0][names.index("front")])) == 0,
          "wet: values as in the file")

    profiles = run.profiles
    check(list(profiles) == ["T0", "T0.1", "T0.2"], f"wet: profiles {list(profiles)}")
    for label, profile in profiles.items():
        check(profile.columns == ["x", "h"], f"wet: profile {label} columns {profile.columns}")
        check(profile.units == {"x": "m", "h": "m"}, f"wet: profile {label} units")
        check(profile["x"].shape == (nx,), f"wet: profile {label} has {len(profile)} rows, "
                                           f"nx = {nx}")
    check([p.T for p in profiles.values()] == [0.0, 0.1, 0.2], "wet: profile times")
    check(np.all(np.diff(profiles["T0"]["x"]) > 0), "wet: profile x increasing")

    frames = run.field_frames
    check(len(frames) >= 2, f"wet: {len(frames)} field frames")
    check(all(b.t > a.t for a, b in zip(frames, frames[1:])), "wet: field frames in time order")
    check(frames[0].t == 0 and frames[0].step == 0, "wet: the first frame at t = 0")
    last = frames[-1]
    check(last.step == summary["steps"], f"wet: last field frame at step {last.step}")
    check(math.isclose(last.t, summary["t_end_s"], rel_tol=1e-9), "wet: last frame time")
    for name, components in (("fill_fraction", None), ("cell_type", None), ("velocity", 3),
                             ("pressure", None)):
        array = last[name]
        shape = (ny, nx) if components is None else (ny, nx, components)
        check(array.shape == shape, f"wet: field {name} shape {array.shape}, expected {shape}")
        check(name in last.units, f"wet: field {name} has a unit")
    check(last.units["velocity"] == "m/s" and last.units["pressure"] == "Pa",
          "wet: field units")
    check(set(np.unique(last["cell_type"]).tolist()) <= set(cosim.CELL_TYPES),
          "wet: cell types are known codes")
    fill = last["fill_fraction"]
    check(fill.min() >= 0 and fill.max() <= 1 + 1e-9, "wet: fill fraction within [0, 1]")
    # The water sits on the bed: row 0 fuller than the top row.
    check(fill[0].mean() > fill[-1].mean(), "wet: row 0 at the bed")
    spacing = last.data["spacing"][0]
    check(math.isclose(spacing, summary["lattice"]["dx_m"], rel_tol=1e-12), "wet: spacing = dx")
    try:
        import pandas  # noqa: F401
    except ImportError:
        print("ok   wet: pandas not installed; DataFrames not checked")
    else:
        frame = probes.dataframe
        check(list(frame.columns) == probes.columns and len(frame) == len(rows),
              "wet: probes DataFrame")
        check(frame.attrs["units"]["t"] == "s", "wet: DataFrame units")


def check_dry(folder):
    run = cosim.open_run(folder)
    summary = run.summary
    grains = int(summary["grains"]["grains"])
    frames = run.grain_frames
    check(len(frames) >= 2, f"dry: {len(frames)} grain frames")
    check(all(b.t > a.t for a, b in zip(frames, frames[1:])), "dry: grain frames in time order")
    for frame in frames:
        table = frame.data
        for name, unit in (("id", "1"), ("x", "m"), ("y", "m"), ("r", "m"), ("vx", "m/s"),
                           ("vy", "m/s"), ("omega", "rad/s")):
            check(name in table and table.units[name] == unit,
                  f"dry: frame {frame.step}: column {name} [{unit}]")
            check(name in table and table[name].shape == (grains,),
                  f"dry: frame {frame.step}: {name} has {grains} values")
    final = run.final_state
    check(final.columns == ["id", "x", "y", "r", "vx", "vy", "omega"],
          f"dry: final_state columns {final.columns}")
    last = frames[-1].data
    check(frames[-1].step == summary["steps"], f"dry: last frame at step {frames[-1].step}")
    order_frame, order_final = np.argsort(last["id"]), np.argsort(final["id"])
    for name in ("x", "y", "r", "vx", "vy", "omega"):
        check(np.allclose(last[name][order_frame], final[name][order_final], rtol=1e-12,
                          atol=0), f"dry: last frame's {name} = final_state.csv's")
    deposit = run.deposit_profile
    check(deposit is not None and deposit.units == {"x": "m", "height": "m"},
          "dry: deposit profile units")
    check(run.probes.units.get("grains_kinetic_energy") == "J/m", "dry: grain probe units")
    check(run.field_frames == [], "dry: no fluid frames")


def check_vtk_encodings(wet_folder):
    """With VTK installed (python3-paraview or python3-vtk9): the built-in reader reads what
    VTK's writer writes in every encoding (appended raw or base64, inline
    base64, ascii; zlib-compressed or not; 32- or 64-bit headers), and reads
    the run's frames as VTK's reader does."""
    try:
        from vtkmodules.util.numpy_support import numpy_to_vtk
        from vtkmodules.vtkCommonDataModel import vtkImageData
        from vtkmodules.vtkIOXML import vtkXMLImageDataWriter
    except ImportError:
        print("ok   VTK not installed; encodings not cross-checked")
        return
    import tempfile
    image = vtkImageData()
    image.SetDimensions(8, 6, 1)
    rng = np.random.default_rng(1)
    fill, velocity = rng.random(35), rng.random((35, 3))
    for name, values in (("fill_fraction", fill), ("velocity", velocity)):
        array = numpy_to_vtk(values, deep=True)
        array.SetName(name)
        image.GetCellData().AddArray(array)
    folder = tempfile.mkdtemp()
    for mode, compressed, encoded in (("Appended", True, False), ("Appended", True, True),
                                      ("Appended", False, False), ("Binary", True, True),
                                      ("Binary", False, True), ("Ascii", False, False)):
        writer = vtkXMLImageDataWriter()
        writer.SetInputData(image)
        path = os.path.join(folder, f"{mode}_{compressed}_{encoded}.vti")
        writer.SetFileName(path)
        getattr(writer, f"SetDataModeTo{mode}")()
        writer.SetEncodeAppendedData(encoded)
        writer.SetCompressorTypeToZLib() if compressed else writer.SetCompressorTypeToNone()
        writer.SetHeaderTypeToUInt64() if encoded else writer.SetHeaderTypeToUInt32()
        writer.Write()
        data = cosim.read_image_data(path)["cell_data"]
        check(np.array_equal(data["fill_fraction"].ravel(), fill) and
              np.array_equal(data["velocity"].reshape(-1, 3), velocity),
              f"vtk: {mode}, compressed {compressed}, base64 {encoded}")
    ours = cosim.open_run(wet_folder).field_frames[-1]
    theirs = cosim.open_run(wet_folder, use_vtk=True).field_frames[-1]
    for name in ("fill_fraction", "cell_type", "velocity", "pressure"):
        check(np.array_equal(ours[name], theirs[name]), f"vtk: {name} as VTK reads it")
    print("ok   VTK encodings cross-checked")


check_wet(sys.argv[1])
check_dry(sys.argv[2])
check_vtk_encodings(sys.argv[1])
print(f"cosim from {os.path.dirname(cosim.__file__)}")
if failures:
    print(f"{len(failures)} check(s) failed")
    sys.exit(1)
print("ok   all checks")
