"""Pictures of a granupress run's snapshots, drawn by ParaView (run by `granupress render`).

    pvpython core/analysis/render_snapshots.py RESULTS_DIR [--out DIR] [--bonds] [--size W H] [--color-by ARRAY]

Reads RESULTS_DIR/snapshots.xdmf and writes snapshot_first.png and snapshot_last.png (the first and
the last snapshot, with one camera, so that the two compare): particles as spheres of their radius
coloured by granule (or by another particle array), optionally the intact bonds as lines. Without a
display it starts its own virtual one (Xvfb, Debian 'xvfb').
Exit codes: 0 success, 2 bad input, 1 anything else.
"""
import argparse
import builtins
import colorsys
import os
import select
import shutil
import subprocess
import sys
import time

# pvpython runs scripts with paraview.simple's names already imported (its max, min shadow the built-ins).
PARTICLE_ARRAYS = ("granule", "material", "radius_m", "velocity_m_s", "angular_velocity_rad_s", "id", "intact_bonds")


def parse():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("dir", help="a run's output folder (holds snapshots.xdmf)")
    ap.add_argument("--out", default="", help="folder for the PNGs (default: the results folder)")
    ap.add_argument("--bonds", action="store_true", help="also draw the intact bonds as lines")
    ap.add_argument("--size", type=int, nargs=2, default=[1000, 750], metavar=("W", "H"))
    ap.add_argument("--color-by", default="granule", choices=PARTICLE_ARRAYS)
    return ap.parse_args()


def start_display():
    """Without a display, a virtual one: Xvfb picks a free number itself (-displayfd), so runs side by
    side cannot take the same one. Returns the server or None."""
    if os.environ.get("DISPLAY"):
        return None
    xvfb = shutil.which("Xvfb")
    if not xvfb:
        print("error: no display and no Xvfb: install the Debian package 'xvfb'", file=sys.stderr)
        raise SystemExit(2)
    def die_with_us():  # the server ends when pvpython does, even when VTK aborts it
        import ctypes
        import signal
        ctypes.CDLL("libc.so.6").prctl(1, signal.SIGTERM)  # PR_SET_PDEATHSIG

    r, w = os.pipe()
    # -noreset: an X server resets when its last client leaves, and ParaView's start-up probe of
    # OpenGL is such a client: the window opened next would find the server resetting.
    server = subprocess.Popen([xvfb, "-displayfd", str(w), "-screen", "0", "1920x1080x24", "-nolisten", "tcp", "-noreset"],
                              pass_fds=(w,), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, preexec_fn=die_with_us)
    os.close(w)
    number = b""
    deadline = time.time() + 20
    while not number.endswith(b"\n") and time.time() < deadline:
        ready, _, _ = select.select([r], [], [], 0.5)
        if ready:
            chunk = os.read(r, 16)
            if not chunk:
                break
            number += chunk
    os.close(r)
    if not number.strip().isdigit():
        server.kill()
        print("error: Xvfb did not start", file=sys.stderr)
        raise SystemExit(1)
    os.environ["DISPLAY"] = ":" + number.strip().decode()
    return server


def main():
    args = parse()
    xdmf = os.path.join(args.dir, "snapshots.xdmf")
    if not os.path.isfile(xdmf):
        print("error: %s: no such file (the folder of a granupress run's results)" % xdmf, file=sys.stderr)
        return 2
    out = args.out or args.dir
    os.makedirs(out, exist_ok=True)

    from paraview import simple as pv
    from paraview import servermanager as sm

    t0 = time.time()
    reader = pv.XDMFReader(FileNames=[os.path.abspath(xdmf)])
    times = reader.TimestepValues
    times = list(times) if hasattr(times, "__len__") else [times]
    if not times:
        print("error: %s holds no snapshot" % xdmf, file=sys.stderr)
        return 2

    # One grid of the spatial collection of each time step: the particles (first) or the bonds.
    def block(name, index):
        f = pv.ProgrammableFilter(Input=reader)
        f.OutputDataSetType = "vtkUnstructuredGrid"
        f.Script = (
            "inp = self.GetInputDataObject(0, 0)\n"
            "out = self.GetOutputDataObject(0)\n"
            "pick = None\n"
            "for k in range(inp.GetNumberOfBlocks()):\n"
            "    md = inp.GetMetaData(k) if inp.HasMetaData(k) else None\n"
            "    nm = md.Get(inp.NAME()) if md is not None and md.Has(inp.NAME()) else ''\n"
            "    if nm.split('[')[0] == %r: pick = inp.GetBlock(k)\n"
            "if pick is None and inp.GetNumberOfBlocks() > %d and %d == 0: pick = inp.GetBlock(%d)\n"
            "if pick is not None: out.ShallowCopy(pick)\n" % (name, index, index, index))
        f.RequestInformationScript = ""
        f.RequestUpdateExtentScript = ""
        f.CopyArrays = 0
        return f

    particles = block("particles", 0)
    view = pv.CreateRenderView()
    view.ViewSize = list(args.size)
    view.Background = [1, 1, 1]
    try:
        view.UseColorPaletteForBackground = 0
    except AttributeError:
        pass
    view.OrientationAxesVisibility = 1

    rep = pv.Show(particles, view)
    rep.SetRepresentationType("Point Gaussian")
    rep.ShaderPreset = "Sphere"
    rep.ScaleByArray = 1
    rep.SetScaleArray = ["POINTS", "radius_m"]
    rep.UseScaleFunction = 0
    rep.GaussianRadius = 1.0
    pv.ColorBy(rep, ("POINTS", args.color_by))
    lut = pv.GetColorTransferFunction(args.color_by)

    # The first snapshot: its bounds set the camera of both pictures.
    view.ViewTime = times[0]
    particles.UpdatePipeline(times[0])
    data = sm.Fetch(particles)
    n_first = data.GetNumberOfPoints()
    if n_first == 0:
        print("error: %s: the first snapshot holds no particles" % xdmf, file=sys.stderr)
        return 1
    rmax = data.GetPointData().GetArray("radius_m").GetRange()[1]
    b = [v + (rmax if k % 2 else -rmax) for k, v in enumerate(data.GetBounds())]  # the spheres' extent
    if args.color_by in ("granule", "material"):
        # Categories: neighbouring numbers get far-apart hues (golden-angle steps); -1 (no granule) grey.
        values = set()
        for t in (times[0], times[-1]):
            particles.UpdatePipeline(t)
            a = sm.Fetch(particles).GetPointData().GetArray(args.color_by)
            values.update(int(round(a.GetValue(i))) for i in range(a.GetNumberOfTuples()))
        lut.InterpretValuesAsCategories = 1
        ann, colors = [], []
        for v in sorted(values):
            ann += [str(v), str(v)]
            if v < 0:
                colors += [0.6, 0.6, 0.6]
            else:
                colors += list(colorsys.hsv_to_rgb((v * 0.618033988749895) % 1.0, 0.75 if v % 2 else 0.95, 0.95 if v % 3 else 0.8))
        lut.Annotations = ann
        lut.IndexedColors = colors
    else:
        lut.ApplyPreset("Viridis (matplotlib)", True)
        rep.RescaleTransferFunctionToDataRange(True, False)
        bar = pv.GetScalarBar(lut, view)
        bar.Title = args.color_by
        bar.ComponentTitle = ""
        bar.TitleColor = bar.LabelColor = [0, 0, 0]
        rep.SetScalarBarVisibility(view, True)

    if args.bonds:
        bonds = block("bonds", 1)
        brep = pv.Show(bonds, view)
        brep.SetRepresentationType("Wireframe")
        pv.ColorBy(brep, None)
        brep.AmbientColor = brep.DiffuseColor = [0.1, 0.1, 0.1]
        brep.LineWidth = 1.0

    label = pv.Text(Text="")
    lrep = pv.Show(label, view)
    lrep.Color = [0, 0, 0]
    lrep.FontSize = 14
    lrep.WindowLocation = "Upper Left Corner"

    # An oblique view from above and the side (z is up in every shipped scene), fitted to the first bed.
    cx, cy, cz = (b[0] + b[1]) / 2, (b[2] + b[3]) / 2, (b[4] + b[5]) / 2
    size = builtins.max(b[1] - b[0], b[3] - b[2], b[5] - b[4])
    view.ViewTime = times[0]
    pv.Render(view)  # the first render resets the camera: set ours after it
    view.CameraFocalPoint = [cx, cy, cz]
    view.CameraPosition = [cx + 1.1 * size, cy - 1.8 * size, cz + 0.75 * size]
    view.CameraViewUp = [0, 0, 1]
    view.CameraParallelProjection = 0
    view.ResetCamera(b[0], b[1], b[2], b[3], b[4], b[5])
    # Closer, for less margin, unless the bed is taller than wide (a bulk bed in a narrow die),
    # which the bounding sphere of ResetCamera then only just holds.
    closer = 0.75 if (b[5] - b[4]) <= builtins.max(b[1] - b[0], b[3] - b[2]) else 1.0
    view.CameraPosition = [c + closer * (p - c) for p, c in zip(view.CameraPosition, view.CameraFocalPoint)]
    camera = [list(view.CameraPosition), list(view.CameraFocalPoint), list(view.CameraViewUp)]

    written = []
    for name, t in (("first", times[0]), ("last", times[-1])):
        view.ViewTime = t
        particles.UpdatePipeline(t)
        n = sm.Fetch(particles).GetNumberOfPoints()
        label.Text = "%s snapshot: t = %.4g ms, %d particles" % (name, t * 1e3, n)
        path = os.path.join(out, "snapshot_%s.png" % name)
        view.CameraPosition, view.CameraFocalPoint, view.CameraViewUp = camera  # one camera for both
        pv.SaveScreenshot(path, view, ImageResolution=list(args.size), TransparentBackground=0, CompressionLevel="9")
        written.append(path)
    print("render: %s (%d snapshots, %.1f s)" % (", ".join(written), len(times), time.time() - t0))
    return 0


if __name__ == "__main__":
    server = None
    try:
        server = start_display()
        rc = main()
    except SystemExit as e:
        rc = e.code if isinstance(e.code, int) else 1
    except Exception:  # a traceback, then exit code 1 (not the teardown's)
        import traceback
        traceback.print_exc()
        rc = 1
    if server is not None:
        server.terminate()
        server.wait()
    # pvpython under Xvfb fails with a GLX error while it tears down its render windows at exit,
    # after the pictures are written: leave at once, with our own exit code.
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(rc)
