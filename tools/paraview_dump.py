"""Render a flexdem dump with ParaView (headless), as a user would see it in ParaView.

    xvfb-run -a pvpython tools/paraview_dump.py DUMP_DIR TIME OUT.png

Opens DUMP_DIR/particles.pvd (particles and walls) and, if present, DUMP_DIR/bonds.pvd, goes
to the frame nearest TIME (s), draws the particles as spheres of their radius coloured by
speed and the bonds as lines coloured by tension, and saves OUT.png. The picture in
docs/net_catch_paraview.png was made with it from `flexdem run scenarios/net_catch.ron`
(time 0.35). BOND_TUBE_RADIUS (m, default 0.012) sets the bonds' tube radius.
"""
import os
import sys

from paraview.simple import *  # noqa: F401,F403 (ParaView's own scripting API)

dump, time, out = sys.argv[1], float(sys.argv[2]), sys.argv[3]
view = CreateView("RenderView")
view.ViewSize = [1280, 800]
view.UseColorPaletteForBackground = 0
view.Background = [1, 1, 1]
view.OrientationAxesVisibility = 0
scene = GetAnimationScene()
scene.UpdateAnimationUsingDataTimeSteps()

collection = PVDReader(FileName=os.path.join(dump, "particles.pvd"))
times = collection.TimestepValues
frame = min(times, key=lambda t: abs(t - time)) if times else 0.0
blocks = [ExtractBlock(Input=collection, Selectors=[f"/Root/Block{k}"]) for k in (0, 1)]


def coloured(display, where, array, preset, title, corner=None):
    """Colours a display by an array with a preset and shows its colour bar."""
    ColorBy(display, (where, array))
    display.LookupTable = GetColorTransferFunction(array)
    display.LookupTable.ApplyPreset(preset, True)
    bar = GetScalarBar(display.LookupTable, view)
    bar.Title, bar.ComponentTitle = title, ""
    bar.TitleColor = bar.LabelColor = [0, 0, 0]
    if corner:
        bar.WindowLocation = corner
    display.SetScalarBarVisibility(view, True)


particles = MergeBlocks(Input=blocks[0])
spheres = Glyph(Input=particles, GlyphType="Sphere")
spheres.ScaleArray = ["POINTS", "radius"]
spheres.ScaleFactor = 2.0  # the sphere source has diameter 1
spheres.GlyphMode = "All Points"
spheres.GlyphType.ThetaResolution = 16
spheres.GlyphType.PhiResolution = 12
shown = Show(spheres, view)
coloured(shown, "POINTS", "speed", "Viridis (matplotlib)", "speed (m/s)")

walls = Show(MergeBlocks(Input=blocks[1]), view)
walls.DiffuseColor = [0.75, 0.75, 0.75]
walls.Opacity = 0.5
ColorBy(walls, None)

bonds_file = os.path.join(dump, "bonds.pvd")
if os.path.exists(bonds_file):
    bonds_source = PVDReader(FileName=bonds_file)
    # Tubes a little thicker than cable spheres, so the bonds show over their particles.
    tubes = Tube(Input=bonds_source, Radius=float(os.environ.get("BOND_TUBE_RADIUS", "0.012")), NumberofSides=8)
    bonds = Show(tubes, view)
    coloured(bonds, "CELLS", "tension", "Cool to Warm", "bond tension (N)", "Upper Right Corner")

view.ViewTime = frame
for source in [spheres] + ([tubes] if os.path.exists(bonds_file) else []):
    source.UpdatePipeline(frame)
shown.RescaleTransferFunctionToDataRange(False, True)
if os.path.exists(bonds_file):
    bonds.RescaleTransferFunctionToDataRange(False, True)
    print("tension range", tubes.CellData["tension"].GetRange())
print("speed range", spheres.PointData["speed"].GetRange())
Render(view)  # the first render places the camera around everything; then ours
view.CameraPosition = [2.25, -1.3, 1.55]
view.CameraFocalPoint = [0.6, 0.55, 0.35]
view.CameraViewUp = [0, 0, 1]
text = Text(Text=f"flexdem net_catch, t = {frame:.3f} s (ParaView, from the dump)")
label = Show(text, view)
label.Color = [0, 0, 0]
label.FontSize = 14
SaveScreenshot(out, view, ImageResolution=[1280, 800])
print(f"saved {out} at t = {frame} s")
