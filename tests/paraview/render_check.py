"""Run by ParaView's pvpython (not the venv python): open a VTK series (.pvd) written by postproc vtk,
render its last time step offscreen to a PNG, and print a JSON report of its point arrays (last line).

usage: DISPLAY=:N pvpython --force-offscreen-rendering render_check.py SERIES.pvd OUT.png  (N: an Xvfb)
   or: xvfb-run -a pvpython --force-offscreen-rendering render_check.py SERIES.pvd OUT.png
Debian's ParaView is built for X only (no EGL/OSMesa), hence Xvfb. Exit 0 with the report; 1 with a
message on stderr when the series cannot be opened or has no points.
"""
import json
import sys

from paraview.simple import *  # noqa: F401,F403  (the ParaView scripting API)
from paraview import servermanager


def main(pvd, png):
    reader = OpenDataFile(pvd)
    if reader is None:
        sys.stderr.write("render_check: ParaView cannot open %s\n" % pvd)
        return 1
    times = [float(t) for t in reader.TimestepValues] if len(reader.TimestepValues) else [0.0]
    UpdatePipeline(time=times[-1], proxy=reader)
    if reader.GetDataInformation().GetNumberOfPoints() == 0:
        sys.stderr.write("render_check: %s has no points at t = %g\n" % (pvd, times[-1]))
        return 1
    view = GetActiveViewOrCreate("RenderView")
    view.OrientationAxesVisibility = 0
    disp = Show(reader, view)
    disp.SetRepresentationType("Points")
    disp.PointSize = 6.0
    if "pressure" in reader.PointData.keys():
        ColorBy(disp, ("POINTS", "pressure"))
    scene = GetAnimationScene()
    scene.UpdateAnimationUsingDataTimeSteps()
    scene.AnimationTime = times[-1]
    # the flume lies in ParaView's x-z plane: look along +y, z up
    view.CameraPosition = [0.0, -10.0, 0.0]
    view.CameraFocalPoint = [0.0, 0.0, 0.0]
    view.CameraViewUp = [0.0, 0.0, 1.0]
    ResetCamera(view)
    Render(view)
    SaveScreenshot(png, view, ImageResolution=[640, 360])
    # the data itself, fetched to this client after rendering
    data = servermanager.Fetch(reader)
    pd = data.GetPointData()
    arrays = {}
    for i in range(pd.GetNumberOfArrays()):
        a = pd.GetArray(i)
        comps = a.GetNumberOfComponents()
        arrays[a.GetName()] = {"tuples": a.GetNumberOfTuples(), "components": comps,
                               "type": a.GetDataTypeAsString(),
                               "range": list(a.GetRange(-1 if comps > 1 else 0))}
    print(json.dumps({"points": data.GetNumberOfPoints(), "times": times, "arrays": arrays}))
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.stderr.write("usage: pvpython render_check.py SERIES.pvd OUT.png\n")
        sys.exit(2)
    rc = main(sys.argv[1], sys.argv[2])
    # Success ends by falling off the script: sys.exit() after a render makes this X-only ParaView's
    # teardown fail under Xvfb (X_GLXMakeCurrent GLXBadContext, exit 1).
    if rc:
        sys.exit(rc)
