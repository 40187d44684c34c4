#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""How trimmed energies converge (§7.2 and beyond), and what it costs.

    /usr/bin/python3 bench/trim_convergence.py

For a waved bicubic 7 x 7 patch trimmed to an annulus and to a triangle, the
energy of eq. (15) from the solver (rules of solver_cpp/src/trimming.cpp, ghost
0) against the independent reference of tests/geometry/trim_reference.py
(scipy, exact regions), for each leaf rule and subdivision depth, and for the
polygon tolerance; then the time to build and relax the Fig. 1 examples.
Prints the JSON and writes bench/results/trim_convergence.json.
"""

import json
import os
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def _setup_paths():
    sys.path.insert(0, ROOT)
    sys.path.append("/usr/lib/freecad/lib")
    import FreeCAD  # noqa: F401


def energy_case(model, loops, reference, **options):
    from DNurbsWorkbench import solver
    from DNurbsWorkbench.geometry.trim import TrimmedModel

    start = time.perf_counter()
    trim = TrimmedModel(model, loops, ghost=0.0, **options)
    built = time.perf_counter() - start
    sim = trim.simulation(solver.Material(tension=(1.0, 2.0), rigidity=(0.3, 0.5, 0.7)))
    energy = sim.energy()["potential"]
    stats = trim.statistics()
    return {"options": options, "relative_error": abs(energy - reference) / reference,
            "quadrature_points": stats["quadrature_points"],
            "polygon_vertices": stats["polygon_vertices"], "build_s": round(built, 4)}


def convergence():
    import numpy as np

    from tests.geometry import test_trim_energy as cases
    from tests.geometry import trim_reference as ref

    model, poles, knots = cases.waved_model()
    surface = ref.Surface(poles, knots, cases.P)
    spans = np.unique(knots)
    regions = {"annulus": (cases.annulus_loops, ref.Annulus((0.5, 0.5), 0.4, 0.2)),
               "triangle": (cases.triangle_loops, ref.Polygon(cases.TRIANGLE))}
    out = {}
    for name, (loops, region) in regions.items():
        reference = ref.energy(surface, region, spans, cases.TENSION, cases.RIGIDITY)
        runs = [energy_case(model, loops(), reference, leaf="points", depth=d) for d in range(0, 8)]
        runs += [energy_case(model, loops(), reference, leaf="slices", depth=d) for d in range(0, 4)]
        runs += [energy_case(model, loops(), reference, leaf="slices", tolerance=t)
                 for t in (1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9)]
        runs += [energy_case(model, loops(), reference, leaf="triangles", depth=1)]
        out[name] = {"reference_energy": reference, "runs": runs}
    return out


def fig1_timing():
    from DNurbsWorkbench.geometry import trim_fig1

    out = {}
    for name in ("triangle", "annulus"):
        start = time.perf_counter()
        result = getattr(trim_fig1, name)()
        out[name] = {"seconds_80_steps_7_faces": round(time.perf_counter() - start, 3),
                     "trim": result["trim"], "spring_gap_mm": result["spring_gap"]}
    return out


def main():
    _setup_paths()
    result = {"convergence": convergence(), "fig1": fig1_timing()}
    text = json.dumps(result, indent=1, default=float)
    print(text)
    os.makedirs(os.path.join(ROOT, "bench", "results"), exist_ok=True)
    with open(os.path.join(ROOT, "bench", "results", "trim_convergence.json"), "w") as f:
        f.write(text + "\n")


if __name__ == "__main__":
    main()
