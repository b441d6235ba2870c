"""Python access to the granular-wave co-simulation's runs.

    import cosim
    run = cosim.open_run("runs/dam_break")
    run.probes["front_Z"], run.probes.units["t"]     # numpy arrays, units
    run.profiles["T0.5"]["h"]                        # a surface profile
    run.grain_frames[-1].data["x"]                   # grains at the last frame
    run.field_frames[0]["velocity"]                  # (ny, nx, 3), m/s
    run.probes.dataframe                             # with pandas installed

    for sample in cosim.Monitor("tcp://127.0.0.1:5570", timeout=10):
        print(sample.step, sample.probes)

Units are SI ("1" for pure numbers; T = t sqrt(g/h0)).
"""
from .run import CELL_TYPES, FIELD_UNITS, Frame, Run, Table, open_run, read_csv
from .vtk_xml import VtkFormatError, read_collection, read_image_data, read_poly_data

__version__ = "0.1.0"


def __getattr__(name):
    # The monitor needs pyzmq and protobuf: imported only when asked for.
    if name in ("Monitor", "Sample", "MonitorTimeout"):
        from . import monitor
        return getattr(monitor, name)
    raise AttributeError(f"module 'cosim' has no attribute {name!r}")


__all__ = ["open_run", "Run", "Table", "Frame", "read_csv", "CELL_TYPES", "FIELD_UNITS",
           "Monitor", "Sample", "MonitorTimeout", "read_collection", "read_image_data",
           "read_poly_data", "VtkFormatError"]
