# Renders one snapshot of an ldem result to a PNG with ParaView, no display
# needed beyond a virtual one (docs/derived.md, "Rendering headless"):
#   xvfb-run -a -s "-screen 0 1280x800x24" pvpython scripts/render-snapshot.py \
#       results/sim1.xmf --time 0.2 -o sim1_0.2.png
# The corner-node grid of the XDMF sidecar (RESULT.xmf beside RESULT.h5) as a
# Surface coloured by the displacement magnitude, at the snapshot nearest
# --time (default: the last). Debian: python3-paraview, xvfb, xauth.
import argparse
import os
import sys

from paraview.simple import (ColorBy, GetActiveViewOrCreate, GetColorTransferFunction,
                             SaveScreenshot, Show, XDMFReader)

parser = argparse.ArgumentParser(description="one snapshot of an ldem result as a PNG")
parser.add_argument("result", help="RESULT.xmf, or RESULT.h5 with its sidecar beside it")
parser.add_argument("--time", type=float, help="snapshot time (s); default: the last")
parser.add_argument("--block", default="corner", choices=["corner", "centre"],
                    help="the grid to show: corner or centre nodes (default corner)")
parser.add_argument("--size", type=int, nargs=2, default=[1280, 800], metavar=("W", "H"))
parser.add_argument("-o", "--out", required=True, help="PNG file to write")
a = parser.parse_args()

xmf = os.path.splitext(a.result)[0] + ".xmf"
if not os.path.exists(xmf):
    sys.exit(f"render-snapshot: no {xmf} (ldemctl writes it beside the .h5)")
reader = XDMFReader(FileNames=[xmf])
times = list(reader.TimestepValues or [])
if not times:
    sys.exit(f"render-snapshot: {xmf} has no snapshots (scenario output.snapshot_times)")
time = times[-1] if a.time is None else min(times, key=lambda t: abs(t - a.time))
# The temporal collection's members are named <block>_<index>.
reader.GridStatus = [g for g in reader.GetProperty("GridInfo")[::2]
                     if g.startswith(a.block + "_")]
reader.PointArrayStatus = ["displacement"]

view = GetActiveViewOrCreate("RenderView")
view.ViewSize = a.size
view.ViewTime = time
view.OrientationAxesVisibility = 1
display = Show(reader, view)
display.SetRepresentationType("Surface")
ColorBy(display, ("POINTS", "displacement", "Magnitude"))
display.RescaleTransferFunctionToDataRange(False, True)
display.SetScalarBarVisibility(view, True)
GetColorTransferFunction("displacement").ApplyPreset("Viridis (matplotlib)", True)
view.CameraPosition = [1, -2, 1.2]  # from the front, above ground, z up
view.CameraFocalPoint = [0, 0, 0]
view.CameraViewUp = [0, 0, 1]
view.ResetCamera()
SaveScreenshot(a.out, view, ImageResolution=a.size)
print(f"render-snapshot: {a.out}: |displacement| at t = {time:.6g} s of {xmf}")
