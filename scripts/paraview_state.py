"""ParaView state for a run folder: the water as the surface contour at fill
fraction 0.5, the grains as discs (sphere glyphs scaled by their radius), at
the last frame or a chosen time, with a screenshot.

    pvpython scripts/paraview_state.py RUN_DIR [--time T_SECONDS] [--screenshot OUT.png]
                                       [--size 1600x600]
    pvbatch  scripts/paraview_state.py ...          (no window; Debian: under xvfb-run -a)

In the ParaView GUI: View > Python Shell > Run Script, after setting
sys.argv = ["paraview_state.py", "RUN_DIR"]. The run folder's fluid.pvd and
grains.pvd are opened as time series (docs/outputs.md), so the animation
toolbar steps through the frames.
"""
import argparse
import os
import sys

from paraview import simple as pv

WATER = [0.20, 0.45, 0.85]  # blue: the water below its surface
SURFACE = [0.05, 0.15, 0.45]
GRAIN = [0.85, 0.55, 0.20]  # sand: the grains
OUTLINE = [0.3, 0.3, 0.3]
BACKGROUND = [1.0, 1.0, 1.0]


def solid(display, colour):
    """One flat colour (no colour map, no shading): the picture's colours are
    the ones named above, whatever the lights."""
    display.ColorArrayName = ["POINTS", ""]
    display.DiffuseColor = colour
    display.AmbientColor = colour
    display.Ambient = 1.0
    display.Diffuse = 0.0


def parse(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("run", help="a run folder (holding fluid.pvd and/or grains.pvd)")
    p.add_argument("--time", type=float, help="physical time in s (default: the last frame)")
    p.add_argument("--screenshot", help="save a PNG here")
    p.add_argument("--size", default="1600x600", help="screenshot size WIDTHxHEIGHT")
    return p.parse_args(argv)


def main(argv):
    args = parse(argv)
    fluid_pvd = os.path.join(args.run, "fluid.pvd")
    grains_pvd = os.path.join(args.run, "grains.pvd")
    if not os.path.exists(fluid_pvd) and not os.path.exists(grains_pvd):
        sys.stderr.write(
            "paraview_state: %s has neither fluid.pvd nor grains.pvd (does the scene set "
            "outputs.field_interval?)\n" % args.run)
        return 2
    width, height = (int(v) for v in args.size.lower().split("x"))
    view = pv.CreateView("RenderView")
    view.ViewSize = [width, height]
    view.Background = BACKGROUND
    try:  # ParaView >= 5.10 keeps the background from the colour palette unless told
        view.UseColorPaletteForBackground = 0
    except AttributeError:
        pass
    view.OrientationAxesVisibility = 0
    view.CameraParallelProjection = 1
    times = []

    if os.path.exists(fluid_pvd):
        fluid = pv.PVDReader(registrationName="fluid", FileName=fluid_pvd)
        times = list(fluid.TimestepValues or [])
        # The domain's outline, so that the air above the water shows.
        solid(pv.Show(pv.Outline(registrationName="domain", Input=fluid), view), OUTLINE)
        # Water: the cells whose corner fill fraction is at least 0.5 (the
        # point array fill_fraction), shown flat; the surface: its contour.
        water = pv.Threshold(registrationName="water", Input=fluid)
        water.Scalars = ["POINTS", "fill_fraction"]
        try:
            water.LowerThreshold, water.UpperThreshold = 0.5, 1.0
        except AttributeError:  # ParaView < 5.10
            water.ThresholdRange = [0.5, 1.0]
        water_display = pv.Show(water, view)
        solid(water_display, WATER)
        surface = pv.Contour(registrationName="surface (fill 0.5)", Input=fluid)
        surface.ContourBy = ["POINTS", "fill_fraction"]
        surface.Isosurfaces = [0.5]
        surface_display = pv.Show(surface, view)
        solid(surface_display, SURFACE)
        surface_display.LineWidth = 2.0

    if os.path.exists(grains_pvd):
        grains = pv.PVDReader(registrationName="grains", FileName=grains_pvd)
        if not times:
            times = list(grains.TimestepValues or [])
        # A sphere glyph of diameter 1 scaled by the radius is half the disc:
        # scale factor 2 gives the diameter.
        discs = pv.Glyph(registrationName="grains (discs)", Input=grains, GlyphType="Sphere")
        discs.ScaleArray = ["POINTS", "radius"]
        discs.ScaleFactor = 2.0
        discs.GlyphMode = "All Points"
        discs.GlyphType.ThetaResolution = 24
        discs.GlyphType.PhiResolution = 12
        discs_display = pv.Show(discs, view)
        solid(discs_display, GRAIN)

    if times:
        when = times[-1] if args.time is None else min(times, key=lambda t: abs(t - args.time))
        scene = pv.GetAnimationScene()
        scene.UpdateAnimationUsingDataTimeSteps()
        scene.AnimationTime = when
        view.ViewTime = when
    view.ResetCamera()
    view.CameraPosition = [view.CameraFocalPoint[0], view.CameraFocalPoint[1], 1.0]
    view.CameraViewUp = [0, 1, 0]
    view.ResetCamera()
    pv.Render(view)
    if args.screenshot:
        pv.SaveScreenshot(args.screenshot, view, ImageResolution=[width, height])
        print("paraview_state: %s at t = %s s" % (args.screenshot,
                                                  "%.6g" % view.ViewTime if times else "?"))
    return 0


if __name__ == "__main__":
    status = main(sys.argv[1:])
    if pv.servermanager.vtkProcessModule.GetProcessType() == \
            pv.servermanager.vtkProcessModule.PROCESS_BATCH:
        # Debian's pvbatch 5.11 can crash while tearing down its X window
        # after the work is done; leave without the teardown.
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(status)
    sys.exit(status)
