"""Render a crater result's damage on a cut through the shot line, with ParaView's own XDMF reader.

Run with pvpython (Debian's paraview / python3-paraview):

    pvpython --force-offscreen-rendering tests/paraview/render_damage.py RESULT.xdmf OUT.png [--time T]

It opens the XDMF beside a result file (DESIGN §5), takes the snapshot at T (default: the last one,
the state where the run ended), cuts the model with the plane y = 0+ (the shot line lies in it; in a
quarter or half model that is the symmetry plane, so the cut is taken just inside it), colours the
cut by the cell field `damage` and saves a PNG. It prints one JSON line with what the reader saw:
the time shown, the cells of the cut and the damage range on it, so a test can check the picture
shows the physics and not an empty frame.
"""
import argparse
import json

from paraview import simple as pv


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("xdmf")
    parser.add_argument("png")
    parser.add_argument("--time", type=float, default=None)
    parser.add_argument("--size", default="1000x700")
    parser.add_argument("--zoom", type=float, nargs=6, metavar=("XMIN", "XMAX", "YMIN", "YMAX", "ZMIN", "ZMAX"),
                        help="frame this box (m) instead of the whole model")
    args = parser.parse_args()

    reader = pv.XDMFReader(FileNames=[args.xdmf])
    reader.CellArrayStatus = ["damage", "part"]
    reader.UpdatePipelineInformation()
    times = list(reader.TimestepValues) if reader.TimestepValues else [0.0]
    time = times[-1] if args.time is None else min(times, key=lambda t: abs(t - args.time))

    reader.UpdatePipeline(time)
    bounds = reader.GetDataInformation().GetBounds()
    eps = 1e-6 * max(bounds[1] - bounds[0], bounds[3] - bounds[2], bounds[5] - bounds[4])
    cut = pv.Slice(Input=reader)
    cut.SliceType = "Plane"
    cut.SliceType.Origin = [0.0, max(bounds[2], 0.0) + eps, 0.0]
    cut.SliceType.Normal = [0.0, 1.0, 0.0]
    cut.UpdatePipeline(time)
    info = cut.GetDataInformation()
    damage = info.GetCellDataInformation().GetArrayInformation("damage")
    low, high = damage.GetComponentRange(0) if damage else (float("nan"), float("nan"))

    width, height = (int(v) for v in args.size.split("x"))
    view = pv.CreateView("RenderView")
    view.ViewSize = [width, height]
    view.ViewTime = time
    view.OrientationAxesVisibility = 0
    view.UseColorPaletteForBackground = 0
    view.Background = [1.0, 1.0, 1.0]
    shown = pv.Show(cut, view)
    pv.ColorBy(shown, ("CELLS", "damage"))
    lut = pv.GetColorTransferFunction("damage")
    lut.ApplyPreset("Inferno (matplotlib)", True)
    lut.RescaleTransferFunction(0.0, 1.0)
    bar = pv.GetScalarBar(lut, view)
    bar.Title = "damage"
    bar.ComponentTitle = ""
    bar.TitleColor = bar.LabelColor = [0.0, 0.0, 0.0]
    shown.SetScalarBarVisibility(view, True)
    view.CameraPosition = [0.0, -1.0, 0.0]
    view.CameraFocalPoint = [0.0, 0.0, 0.0]
    view.CameraViewUp = [0.0, 0.0, 1.0]
    view.ResetCamera()
    if args.zoom:
        view.CameraParallelProjection = 1
        view.ResetCamera(*args.zoom)
    pv.SaveScreenshot(args.png, view, ImageResolution=[width, height])
    print(json.dumps({"time": time, "snapshots": len(times), "cells": info.GetNumberOfCells(),
                      "damage_min": low, "damage_max": high}))


if __name__ == "__main__":
    main()
