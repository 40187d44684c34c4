#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""D-NURBS surface fitting against FreeCAD's own fitting tools, same point sets.

    /usr/bin/python3 bench/fit_vs_peers.py [CASE ...] [--repeat N] [--rounds R] [--threads T] [--cpus 0,1]

Cases: Fig. 3 of the paper (19 points on a hemisphere, 7x7 quadratic net; 19
points on a convex/concave sheet, 7x7 quadratic; 25 points on a wave, 5x5
quadratic) and noisy scans of 2,000 and 20,000 points (10x10 bicubic).
Methods:
  approxSurface      ReverseEngineering.approxSurface at the same net (its defaults otherwise)
  approxSurface_fit  the same with the largest net it accepts when it refuses ours
  approximate        Part.BSplineSurface().approximate (gridded data only), degree-matched
  approximate_auto   the same with its defaults (it picks degree and net)
  dnurbs             dn.fit_surface at the same net, default spring constant
  dnurbs_gcv         dn.fit_surface with c chosen by GCV
Every (case, method) runs in its own subprocess (OpenCASCADE can crash; approxSurface
prints to stdout), timed inside it around the fitting call only (best of N,
after a warm-up; also the CPU time of all the process's threads). Timings on a
shared machine are noisy, so approxSurface and D-NURBS are timed in R rounds
(default 3) of N fits each (default 3, the best kept), each round running the
two back to back so that both see the same load: a row's time is the median
over rounds, and the speed-up is the median of the rounds' ratios (all listed).
approxSurface runs part of its work on several threads; D-NURBS runs with
fit_surface's default threads (1) unless --threads T gives it T OpenMP threads,
and --cpus pins every worker to the listed CPUs (e.g. --cpus 0: both methods
on one core). Every
result is measured here, one way for all: the distance
of each data point to the result (nearest point, the compiled projection on the
exact conversion of the surface, cross-checked against OCCT's distToShape on a
subsample), and the thin-plate energy ½∫|s_uu|² + 2|s_uv|² + |s_vv|² over the
surface reparametrized to [0, 1]² (dn.solver.matrices with frozen weights).
Prints the JSON and writes bench/results/fit_vs_peers[_threadsT][_cpusL].{json,md}.
"""

import json
import os
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TIMEOUT_S = 900
METHODS = ("approxSurface", "approxSurface_fit", "approximate", "approximate_auto", "dnurbs", "dnurbs_gcv")


def _setup_paths():
    sys.path.insert(0, ROOT)  # this checkout before FreeCAD's Mod folders
    try:
        import FreeCAD  # noqa: F401
    except ImportError:
        sys.path.append("/usr/lib/freecad/lib")
        import FreeCAD  # noqa: F401
    import Part  # noqa: F401


def cases():
    """name -> (points (n, 3), poles, degree, grid (nu, nv, 3) or None)."""
    from DNurbsWorkbench.geometry import _fit_samples as S
    grid = S.wave_25_grid()
    return {
        "hemisphere_19": (S.hemisphere_19(), (7, 7), (2, 2), None),
        "convex_concave_19": (S.convex_concave_19(), (7, 7), (2, 2), None),
        "wave_25": (grid.reshape(-1, 3), (5, 5), (2, 2), grid),
        "scan_2000": (S.noisy_scan(2000), (10, 10), (3, 3), None),
        "scan_20000": (S.noisy_scan(20000), (10, 10), (3, 3), None),
    }


# ---------------------------------------------------------------- workers (subprocess)

def _fit(method, points, poles, degree, grid, threads):
    """The result face of one method (raises when the method refuses the data)."""
    import FreeCAD
    import Part
    if method.startswith("approxSurface"):
        import ReverseEngineering
        nu, nv = poles
        if method == "approxSurface_fit":
            nu, nv = _largest_net_accepted(len(points), poles, degree)
        tuples = [tuple(float(x) for x in p) for p in points]
        surface = ReverseEngineering.approxSurface(
            Points=tuples, UDegree=degree[0], VDegree=degree[1], NbUPoles=nu, NbVPoles=nv, Smooth=True,
            Weight=0.1, Grad=1.0, Bend=0.0, Iterations=5, Correction=True, PatchFactor=1.0)
        return Part.Face(surface)
    if method.startswith("approximate"):
        if grid is None:
            raise ValueError("Part.BSplineSurface.approximate takes gridded points only (a 2-D array)")
        rows = [[FreeCAD.Vector(*map(float, p)) for p in row] for row in grid]
        b = Part.BSplineSurface()
        if method == "approximate":
            b.approximate(Points=rows, DegMin=degree[0], DegMax=degree[0], Continuity=1, Tolerance=1e-3,
                          ParamType="Uniform")
        else:
            b.approximate(Points=rows)
        return Part.Face(b)
    from DNurbsWorkbench.geometry.fit import fit_surface
    options = {"c": "gcv"} if method == "dnurbs_gcv" else {}
    if threads:  # 0: fit_surface's default
        options["threads"] = threads
    face, report = fit_surface(points, poles=poles, degree=degree, **options)
    _fit.last_report = {k: report[k] for k in ("c", "iterations", "relaxations", "converged", "equilibrium_shift")
                        if k in report}
    if report.get("gcv"):
        _fit.last_report["gcv"] = {k: report["gcv"][k] for k in ("edf", "trace", "rounds", "at_bound")}
    return face


def _largest_net_accepted(n, poles, degree):
    # approxSurface needs at least as many points as poles.
    nu, nv = poles
    while nu * nv > n and (nu > degree[0] + 1 or nv > degree[1] + 1):
        if nu >= nv and nu > degree[0] + 1:
            nu -= 1
        else:
            nv -= 1
    return nu, nv


def _warm_up(method, threads):
    import numpy as np
    g = np.linspace(0.0, 1.0, 6)
    pts = np.array([(x, y, 0.1 * x * y) for x in g for y in g])
    try:
        _fit(method, pts, (4, 4), (2, 2), pts.reshape(6, 6, 3), threads)
    except Exception:
        pass


def worker(case_name, method, repeat, threads, out_path):
    cpus = os.environ.get("DNURBS_BENCH_CPUS")
    if cpus:  # before any library starts its threads
        os.sched_setaffinity(0, {int(c) for c in cpus.split(",")})
    _setup_paths()
    points, poles, degree, grid = cases()[case_name]
    _warm_up(method, threads)
    out = {"case": case_name, "method": method, "points": len(points)}
    times, cpu = [], []
    face = None
    try:
        for _ in range(repeat):
            t0, c0 = time.perf_counter(), time.process_time()
            face = _fit(method, points, poles, degree, grid, threads)
            times.append(time.perf_counter() - t0)
            cpu.append(time.process_time() - c0)  # all of the process's threads
    except Exception as exc:  # the peer refused: that is a result too
        out["refused"] = "%s: %s" % (type(exc).__name__, exc)
        return out
    out["time_s"], out["cpu_s"] = min(times), min(cpu)
    s = face.Surface
    out["net"] = [s.NbUPoles, s.NbVPoles]
    out["degree"] = [s.UDegree, s.VDegree]
    out.update(getattr(_fit, "last_report", {}))
    face.exportBrep(out_path)
    out["brep"] = out_path
    return out


# ---------------------------------------------------------------- measurement (parent)

def measure(face, points):
    """rms, max of the data's distances to the face; thin-plate energy on [0, 1]²;
    and the largest difference to OCCT's distToShape on a subsample.

    Surfaces the solver cannot hold (degree > 5) are measured by OCCT's
    distToShape for every point and Gauss quadrature of getDN instead."""
    import numpy as np
    import FreeCAD
    import Part
    from DNurbsWorkbench import solver
    from DNurbsWorkbench.geometry._fit_spatial import closest_points

    def occt(idx):
        return np.array([Part.Vertex(FreeCAD.Vector(*map(float, points[i]))).distToShape(face)[0] for i in idx])

    try:
        model = solver.Surface.from_part(face.Surface)
    except ValueError as exc:
        dist = occt(range(len(points)))
        return {"rms": float(np.sqrt(np.mean(dist ** 2))), "max": float(dist.max()),
                "thin_plate": thin_plate_quadrature(face.Surface), "measured_by": "occt (%s)" % exc}
    dist = closest_points(model, points)["distance"]
    rng = np.random.default_rng(0)
    sub = rng.choice(len(points), size=min(200, len(points)), replace=False)
    return {"rms": float(np.sqrt(np.mean(dist ** 2))), "max": float(dist.max()),
            "thin_plate": thin_plate_energy(model), "occt_check": float(np.max(np.abs(occt(sub) - dist[sub])))}


def thin_plate_quadrature(surface, order=10):
    """The thin-plate energy of thin_plate_energy by Gauss quadrature of getDN, per knot span."""
    import numpy as np
    x, w = np.polynomial.legendre.leggauss(order)
    u0, u1, v0, v1 = surface.bounds()
    ku, kv = surface.getUKnots(), surface.getVKnots()
    total = 0.0
    for a, b in zip(ku[:-1], ku[1:]):
        for c, d in zip(kv[:-1], kv[1:]):
            for xi, wi in zip(x, w):
                u = 0.5 * (a + b) + 0.5 * (b - a) * xi
                for yj, wj in zip(x, w):
                    v = 0.5 * (c + d) + 0.5 * (d - c) * yj
                    # derivatives in the unit-square parameters (u - u0) / (u1 - u0)
                    suu = surface.getDN(u, v, 2, 0) * (u1 - u0) ** 2
                    suv = surface.getDN(u, v, 1, 1) * ((u1 - u0) * (v1 - v0))
                    svv = surface.getDN(u, v, 0, 2) * (v1 - v0) ** 2
                    f = suu.Length ** 2 + 2 * suv.Length ** 2 + svv.Length ** 2
                    total += 0.5 * f * wi * wj * 0.25 * (b - a) * (d - c) / ((u1 - u0) * (v1 - v0))
    return total


def thin_plate_energy(model):
    """½ Σ_x P_xᵀ K P_x, K of β = (1, 2, 1) on the surface reparametrized to [0, 1]²."""
    import numpy as np
    from DNurbsWorkbench import solver

    def unit(k):
        k = np.asarray(k, float)
        return (k - k[0]) / (k[-1] - k[0])

    m = solver.Surface(model.poles, model.weights, unit(model.knots_u), unit(model.knots_v),
                       model.degree_u, model.degree_v)
    _, _, K = solver.matrices(m, solver.Material(tension=0.0, rigidity=(1.0, 2.0, 1.0)), weights="frozen")
    Ks = K[0::4, 0::4]
    P = m.poles.reshape(-1, 3)
    return 0.5 * float(np.sum(P * (Ks @ P)))


def run_one(case_name, method, repeat, threads, measured=True):
    """One (case, method) in a subprocess; measured=False: its time only."""
    with tempfile.TemporaryDirectory() as tmp:
        out_path = os.path.join(tmp, "result.brep")
        cmd = [sys.executable, os.path.abspath(__file__), "--worker", case_name, method, str(repeat), str(threads),
               out_path]
        res_path = out_path + ".json"
        env = dict(os.environ)
        env["DNURBS_BENCH_RESULT"] = res_path
        try:
            proc = subprocess.run(cmd, capture_output=True, text=True, timeout=TIMEOUT_S, env=env)
        except subprocess.TimeoutExpired:
            return {"case": case_name, "method": method, "refused": "timeout after %d s" % TIMEOUT_S}
        if proc.returncode != 0 or not os.path.exists(res_path):
            tail = (proc.stderr or "").strip().splitlines()[-3:]
            return {"case": case_name, "method": method,
                    "refused": "crashed (exit %d): %s" % (proc.returncode, " | ".join(tail))}
        with open(res_path) as f:
            out = json.load(f)
        if "brep" in out and not measured:
            out.pop("brep")
        elif "brep" in out:
            import Part
            shape = Part.Shape()
            shape.read(out.pop("brep"))
            out.update(measure(shape.Faces[0], cases()[case_name][0]))
        return out


def markdown(rows):
    lines = ["| case | method | net | rms | max | thin-plate energy | time (s) | CPU (s) | note |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for r in rows:
        if "refused" in r:
            lines.append("| %s | %s | | | | | | | refused: %s |" % (r["case"], r["method"], r["refused"][:90]))
            continue
        notes = []
        if r.get("c") is not None:
            notes.append("c = %.3g" % r["c"])
            if "gcv" in r:
                notes.append("edf %.1f" % r["gcv"]["edf"])
        if len(r.get("times_s", ())) > 1:
            notes.append("median of %d rounds, %.3g-%.3g s" % (len(r["times_s"]), min(r["times_s"]), max(r["times_s"])))
        note = ", ".join(notes)
        lines.append("| %s | %s | %dx%d deg %d,%d | %.3g | %.3g | %.4g | %.3f | %.3f | %s |" % (
            r["case"], r["method"], r["net"][0], r["net"][1], r["degree"][0], r["degree"][1], r["rms"], r["max"],
            r["thin_plate"], r["time_s"], r["cpu_s"], note))
    return "\n".join(lines)


TIMED = ("approxSurface", "dnurbs")  # the pair whose speed ratio the issue sets a target for


def timing_rounds(rows, case_name, rounds, repeat, threads):
    """Rounds 2..R of the timed pair for one case, each method back to back;
    every row gets times_s (all rounds) and time_s (their median)."""
    import statistics
    timed = [r for r in rows if r["case"] == case_name and r["method"] in TIMED and "refused" not in r]
    for r in timed:
        r["times_s"], r["cpus_s"] = [r["time_s"]], [r["cpu_s"]]
    for _ in range(rounds - 1):
        for r in timed:
            again = run_one(case_name, r["method"], repeat, threads, measured=False)
            r["times_s"].append(again.get("time_s", float("nan")))
            r["cpus_s"].append(again.get("cpu_s", float("nan")))
    for r in timed:
        r["time_s"], r["cpu_s"] = statistics.median(r["times_s"]), statistics.median(r["cpus_s"])


def summary(rows):
    import statistics
    by = {(r["case"], r["method"]): r for r in rows}
    out = {}
    for case in sorted({r["case"] for r in rows}):
        a, d = by.get((case, "approxSurface")), by.get((case, "dnurbs"))
        entry = {}
        if a and d and "refused" not in a and "refused" not in d:
            entry["rms_ratio_dnurbs_to_approxSurface"] = d["rms"] / a["rms"] if a["rms"] > 0 else None
            for rounds_key, key, label in (("times_s", "time_s", "speedup"), ("cpus_s", "cpu_s", "cpu_speedup")):
                ratios = [ta / td for ta, td in zip(a.get(rounds_key) or [a[key]], d.get(rounds_key) or [d[key]])]
                entry[label + "_vs_approxSurface"] = statistics.median(ratios)
                entry[label + "_rounds"] = ratios
        elif a and "refused" in a:
            entry["approxSurface"] = "refused"
        out[case] = entry
    return out


def main(argv):
    if argv[:1] == ["--worker"]:
        case_name, method, repeat, threads, out_path = argv[1:6]
        out = worker(case_name, method, int(repeat), int(threads), out_path)
        with open(os.environ["DNURBS_BENCH_RESULT"], "w") as f:
            json.dump(out, f)
        return 0
    if any(a in ("-h", "--help") for a in argv):
        print(__doc__)
        return 0
    _setup_paths()
    repeat, rounds, threads, names, cpus = 3, 3, 0, [], None
    it = iter(argv)
    for a in it:
        if a == "--repeat":
            repeat = int(next(it))
        elif a == "--rounds":
            rounds = max(1, int(next(it)))
        elif a == "--cpus":
            cpus = next(it)
            os.environ["DNURBS_BENCH_CPUS"] = cpus  # inherited by the workers
        elif a == "--threads":
            threads = int(next(it))
        else:
            names.append(a)
    all_cases = cases()
    unknown = [n for n in names if n not in all_cases]
    if unknown:
        print("unknown case(s) %s; cases: %s (--help for the options)" % (", ".join(unknown), ", ".join(all_cases)),
              file=sys.stderr)
        return 2
    names = names or list(all_cases)
    rows = []
    for name in names:
        grid = all_cases[name][3]
        for method in METHODS:
            if method.startswith("approximate") and grid is None:
                continue
            if method == "approxSurface_fit" and len(all_cases[name][0]) >= all_cases[name][1][0] * all_cases[name][1][1]:
                continue
            rows.append(run_one(name, method, repeat, threads))
            print(json.dumps(rows[-1]), file=sys.stderr, flush=True)
        timing_rounds(rows, name, rounds, repeat, threads)
    result = {"rows": rows, "summary": summary(rows), "repeat": repeat, "rounds": rounds,
              "threads": threads or "fit_surface default (%d CPUs)" % len(os.sched_getaffinity(0)),
              "cpus": cpus or "all",
              "machine": {"cpus": os.cpu_count(), "load": os.getloadavg()}}
    os.makedirs(os.path.join(ROOT, "bench", "results"), exist_ok=True)
    # Other configurations than the default get their own files, so that runs can be compared.
    stem = "fit_vs_peers" + ("" if not threads else "_threads%d" % threads) + \
        ("" if not cpus else "_cpus" + cpus.replace(",", "-"))
    with open(os.path.join(ROOT, "bench", "results", stem + ".json"), "w") as f:
        json.dump(result, f, indent=1)
    with open(os.path.join(ROOT, "bench", "results", stem + ".md"), "w") as f:
        f.write(markdown(rows) + "\n\n```\n" + json.dumps(result["summary"], indent=1) + "\n```\n")
    print(json.dumps(result))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
