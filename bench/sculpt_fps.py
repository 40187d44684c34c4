#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Frame rate of the sculpt mode (DNurbs_Sculpt) on a 20 x 20 bicubic surface, dynamic weights.

    /usr/bin/python3 bench/sculpt_fps.py [--seconds S] [--repeat N]

Starts the real FreeCAD window under Xvfb (a fresh user folder with this
checkout as its only add-on), makes a D-NURBS surface feature on a 20 x 20
bicubic B-spline face, enters the sculpt mode with dynamic weights and drives
it with synthetic mouse events sent to the 3D view's viewport, as a user's
would be: a press on the middle of the surface, then a drag around a circle
(60 moves per second) for S seconds, then a release; N such drags (default 3),
the median one reported (``fps_runs`` lists all: other processes share the cores
and the rate follows the CPU they leave, ``cores_used_by_freecad``).

``fps`` counts the frames shown per second of wall-clock time while dragging,
each a new time step of the simulation that Coin has drawn before the next
(sculpt_mode.py). Also reported: the solver's time per step inside the mode
and alone, the mesh update time, the frames per second with FreeCAD's
navigation cube on, and the machine's load (other processes share the 2
cores). Prints the JSON and writes bench/results/sculpt_fps.json.
"""

import json
import os
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
RESULT = os.path.join(ROOT, "bench", "results", "sculpt_fps.json")
POLES = 20
DEFAULT_SECONDS = 10.0
DEFAULT_REPEAT = 3
MOUSE_HZ = 60
DRAG_RADIUS_PX = 40  # the cursor circles up to 80 px above the press: about 12 mm here
SMALL_WINDOW = (800, 600)
TIMEOUT_S = 600


# --- inside FreeCAD -------------------------------------------------------------------

def grid_face(n):
    """A bicubic, non-rational n x n B-spline face, 5 mm pole spacing, gently waved."""
    import math

    import FreeCAD
    import Part

    poles = [[FreeCAD.Vector(5.0 * i, 5.0 * j, 3.0 * math.sin(i / 3.0) * math.cos(j / 4.0))
              for j in range(n)] for i in range(n)]
    mults = [4] + [1] * (n - 4) + [4]
    knots = [float(k) for k in range(n - 2)]
    surface = Part.BSplineSurface()
    surface.buildFromPolesMultsKnots(poles, mults, mults, knots, knots, False, False, 3, 3)
    return Part.Face(surface)


def run_events(seconds, on_timer=None, interval_ms=None):
    """Run the Qt event loop for ``seconds`` (idle waits, as in normal use)."""
    from PySide2 import QtCore

    loop = QtCore.QEventLoop()
    timer = None
    if on_timer is not None:
        timer = QtCore.QTimer()
        timer.setInterval(interval_ms)
        timer.timeout.connect(on_timer)
        timer.start()
    QtCore.QTimer.singleShot(int(seconds * 1000), loop.quit)
    loop.exec_()
    if timer is not None:
        timer.stop()


def drag_circle(mode, seconds, radius_px=DRAG_RADIUS_PX):
    """Press on the middle of the surface, drag around a circle, release; return the
    frames shown per second and the mode's timings while dragging."""
    import math

    import numpy as np
    from PySide2 import QtCore

    from DNurbsWorkbench.gui import sculpt_gestures as gestures

    view = mode.view
    u0, u1 = mode.session.model.domain(0)
    v0, v1 = mode.session.model.domain(1)
    middle = mode.session.model.evaluate(0.5 * (u0 + u1), 0.5 * (v0 + v1))
    centre = gestures.qt_position(view, mode.interaction.screen_position(middle))
    gestures.press(view, centre)
    if mode.session.active is None:
        raise RuntimeError("the synthetic press did not grab the surface")
    started = time.perf_counter()
    grabbed = mode.session.active.target.copy()
    pulls = []
    solver_ms, mesh_ms = [], []
    reports = {"last": None, "cg": [], "substeps": 0, "cpu_ms": []}

    def move():
        t = time.perf_counter() - started
        angle = 2 * math.pi * t / 4.0  # one turn in 4 s
        offset = QtCore.QPointF(radius_px * math.sin(angle), -radius_px * (1 - math.cos(angle)))
        gestures.move(view, centre + offset)
        pulls.append(float(np.linalg.norm(mode.session.active.target - grabbed)))
        solver_ms.append(1e3 * mode.timings["solver"])
        mesh_ms.append(1e3 * mode.timings["draw"])
        report = mode.session.last_step
        if report and id(report) != reports["last"]:
            reports["last"] = id(report)
            reports["cg"].append(report.get("cg_iterations", 0))
            reports["cpu_ms"].append(1e3 * report.get("cpu_seconds", 0.0))
            reports["substeps"] += report.get("substeps", 0)

    frames0, steps0 = mode.frames_shown, mode.scene.frames_drawn
    t0, cpu0 = time.perf_counter(), process_cpu()
    run_events(seconds, move, int(1000 / MOUSE_HZ))
    elapsed = time.perf_counter() - t0
    cores_used = (process_cpu() - cpu0) / elapsed
    frames = mode.frames_shown - frames0
    drawn = mode.scene.frames_drawn - steps0
    gestures.release(view, centre)
    return {"fps": frames / elapsed, "frames": frames, "draws": drawn, "seconds": elapsed,
            "solver_ms_median": median(solver_ms), "mesh_ms_median": median(mesh_ms),
            "cg_iterations_median": median(reports["cg"]), "substeps": reports["substeps"],
            "largest_pull_mm": max(pulls),
            "solver_cpu_ms_median": median(reports["cpu_ms"]),
            "cores_used_by_freecad": cores_used,
            "cpu_ms_per_frame": 1e3 * cores_used * elapsed / max(frames, 1),
            "weights_range": [float(mode.session.p[3::4].min()), float(mode.session.p[3::4].max())]}


def small_window(mode, seconds):
    """The same drag with the main window at SMALL_WINDOW (software OpenGL's cost grows
    with the pixels drawn and composed); the window is restored afterwards."""
    import FreeCADGui

    window = FreeCADGui.getMainWindow()
    maximized, size = window.isMaximized(), window.size()
    window.showNormal()
    window.resize(*SMALL_WINDOW)
    run_events(0.5)
    mode.view.fitAll()
    run_events(0.5)
    from DNurbsWorkbench.gui import sculpt_gestures as gestures

    widget = gestures.viewport(mode.view)
    ratio = widget.devicePixelRatioF()
    region = (widget.width() * ratio, widget.height() * ratio)
    small = drag_circle(mode, seconds, radius_px=DRAG_RADIUS_PX // 2)
    window.resize(size)
    if maximized:
        window.showMaximized()
    run_events(0.5)
    return {"fps_small_window": small["fps"],
            "small_window_viewport_px": [int(region[0]), int(region[1])]}


def process_cpu():
    """CPU seconds used by this process, all its threads (llvmpipe's too)."""
    times = os.times()
    return times.user + times.system


def median(values):
    values = sorted(v for v in values if v > 0)
    return values[len(values) // 2] if values else 0.0


def display_alone(mode, seconds=3.0):
    """Frames per second of the mode's drawing path alone: the mesh alternates between
    two states of the surface, each drawn before the next, with no time steps."""
    from PySide2 import QtCore

    states = [mode.session.model.p, mode.session.surface.p]
    shown = [0]

    def frame():
        mode.session.model.p = states[shown[0] % 2]
        mode.show_state()
        shown[0] += 1

    mode.scene.on_drawn = lambda: QtCore.QTimer.singleShot(0, frame)
    frame()
    started, cpu = time.perf_counter(), process_cpu()
    run_events(seconds)
    elapsed = time.perf_counter() - started
    mode.scene.on_drawn = mode.wake.start
    return {"fps_display_alone": shown[0] / elapsed,
            "display_cpu_ms_per_frame": 1e3 * (process_cpu() - cpu) / max(shown[0], 1)}


def solver_alone(session, steps=30):
    """Time per step of the same session's simulation without the GUI (ms, median)."""
    times = []
    for _ in range(steps):
        started = time.perf_counter()
        session.step()
        times.append(1e3 * (time.perf_counter() - started))
    return median(times)


def measure(seconds, repeats):
    import FreeCAD
    import FreeCADGui

    import DNurbsWorkbench as dn
    from DNurbsWorkbench.gui.sculpt_mode import SculptMode

    FreeCADGui.activateWorkbench("DNurbsWB")
    doc = FreeCAD.newDocument("SculptBench")
    patch = doc.addObject("Part::Feature", "Grid")
    patch.Shape = grid_face(POLES)
    obj = dn.makeSculpt(patch)
    view = FreeCADGui.ActiveDocument.ActiveView
    view.viewIsometric()
    view.fitAll()
    def fresh_mode():
        """A new session: at rest at the feature's equilibrium, as a user starts."""
        mode = SculptMode(obj, weights="dynamic")
        mode.show()
        run_events(1.0)  # first frames, caches
        return mode

    mode = fresh_mode()
    size = mode.interaction._region().getViewportSizePixels()
    result = {"poles": [POLES, POLES], "degree": [3, 3], "weights": "dynamic",
              "scheme": "implicit", "dt": mode.session.dt,
              "viewport_px": [int(size[0]), int(size[1])],
              "grid_samples": list(mode.session.grid.shape)}
    runs = []
    for k in range(repeats):
        if k:
            mode.reject()
            mode = fresh_mode()
        runs.append(drag_circle(mode, seconds))
    runs.sort(key=lambda run: run["fps"])
    result.update(runs[len(runs) // 2])  # the median run, all its numbers
    result["fps_runs"] = [run["fps"] for run in runs]
    result["cores_used_runs"] = [run["cores_used_by_freecad"] for run in runs]
    mode.set_paused(True)
    mode.session.wait()
    result["solver_alone_ms_median"] = solver_alone(mode.session)
    result.update(display_alone(mode))
    mode.reject()
    mode = fresh_mode()
    mode.cube_box.setChecked(True)
    run_events(0.5)
    result["fps_with_navigation_cube"] = drag_circle(mode, min(seconds, 4.0))["fps"]
    mode.reject()
    mode = fresh_mode()
    result.update(small_window(mode, min(seconds, 5.0)))
    mode.reject()
    result["load_average_1min"] = os.getloadavg()[0]
    result["cpus"] = os.cpu_count()
    FreeCAD.closeDocument(doc.Name)
    return result


def gui_main():
    out = os.environ["DNURBS_BENCH_OUT"]
    try:
        result = measure(float(os.environ.get("DNURBS_BENCH_SECONDS", DEFAULT_SECONDS)),
                         int(os.environ.get("DNURBS_BENCH_REPEAT", DEFAULT_REPEAT)))
    except Exception as error:  # report it to the outer process, never hang the window
        import traceback

        result = {"error": f"{type(error).__name__}: {error}",
                  "where": traceback.format_exc().splitlines()[-3:]}
    with open(out, "w") as f:
        json.dump(result, f)
    sys.stdout.flush()
    os._exit(0)


# --- outside: start FreeCAD under Xvfb -------------------------------------------------

def main(argv):
    seconds, repeats = DEFAULT_SECONDS, DEFAULT_REPEAT
    if "--seconds" in argv:
        seconds = float(argv[argv.index("--seconds") + 1])
    if "--repeat" in argv:
        repeats = int(argv[argv.index("--repeat") + 1])
    sys.path.insert(0, ROOT)
    from tests.run_all import make_sandbox

    import shutil

    top, env = make_sandbox()
    out = os.path.join(top, "sculpt_fps.json")
    env.update({"DNURBS_BENCH_OUT": out, "DNURBS_BENCH_SECONDS": str(seconds),
                "DNURBS_BENCH_REPEAT": str(repeats)})
    log = os.path.join(top, "freecad.log")
    cmd = ["xvfb-run", "-a", "-s", "-screen 0 1280x1024x24", "freecad",
           os.path.abspath(__file__)]
    try:
        with open(log, "w") as f:
            subprocess.run(cmd, env=env, stdout=f, stderr=subprocess.STDOUT, cwd=ROOT,
                           timeout=TIMEOUT_S)
        if not os.path.exists(out):
            with open(log, errors="replace") as f:
                sys.stderr.write(f.read()[-3000:])
            raise SystemExit("sculpt_fps: FreeCAD wrote no result")
        with open(out) as f:
            result = json.load(f)
    finally:
        shutil.rmtree(top, ignore_errors=True)
    if "error" in result:
        print(json.dumps(result))
        raise SystemExit("sculpt_fps: " + result["error"])
    result["target_fps"] = 30
    os.makedirs(os.path.dirname(RESULT), exist_ok=True)
    with open(RESULT, "w") as f:
        json.dump(result, f, indent=1)
    print(json.dumps(result))


if __name__ == "__main__":
    main(sys.argv)
else:  # run by FreeCAD as a macro (its __name__ is the file's stem)
    gui_main()
