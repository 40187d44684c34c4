# SPDX-License-Identifier: GPL-3.0-or-later
"""Optimal surface fitting to scattered data with D-NURBS (paper §7.4, Fig. 3).

    face, report = fit_surface(points, poles=(7, 7), degree=(2, 2), mode="approximate", **options)

The surface minimizes the thin-plate-under-tension energy U (eq. 15) plus, in
"approximate" mode, ½ c Σ |d_i - s(u_i, v_i)|²: springs of constant c from each
data point d_i to its nearest material point (eq. 19), re-estimated while the
surface relaxes. In "interpolate" mode the surface passes through every data
point (linear point constraints, frozen weights) with the least energy.
docs/fitting.md explains the options and the report.
"""

import os
import time

import numpy as np

from ._blas import one_blas_thread
from ._fit_frame import check_net, face_sheet, plane_sheet, thin_plate_material, Sheet
from ._fit_input import FitError, as_points
from ._fit_relax import approximate, interpolate
from ._fit_spatial import closest_points

__all__ = ["fit_surface", "FitError"]

DEFAULT_C = 1.0e5

_OPTIONS = {
    "c": DEFAULT_C,           # spring constant (a number > 0) or "gcv"
    "tension": 0.0,           # α of the sheet (relative to rigidity)
    "rigidity": 1.0,          # β of the sheet
    "initial": None,          # a Part.Face (or bounded surface) to start from instead of the best-fit plane
    "margin": 0.0,            # the best-fit plane's rectangle grows by this fraction of its sides
    "params": None,           # (n, 2) first correspondences in [0, 1]², instead of projecting
    "follow": True,           # re-estimate correspondences (False: fixed attachments, Fig. 3(c))
    "max_iterations": 200,    # relax / re-project rounds
    "tolerance": 1e-6,        # rounds end when the distances move < tolerance x (sheet size + 1e4 rms) in rms
    "threads": None,          # OpenMP threads of the projections and cell sums (default 1)
    "gcv_trace": "auto",      # "exact", "hutchinson" or "auto"
    "gcv_probes": 32,         # Hutchinson probes
    "gcv_rounds": 6,          # GCV / re-projection alternations at most
}


def fit_surface(points, poles=(7, 7), degree=(2, 2), mode="approximate", **options):
    """Fit a D-NURBS surface to points; returns (Part.Face, report dict).

    points: (n, 3) array, list of FreeCAD.Vector, Points/Mesh/Shape (or a
    document object with one). report: rms, max (distances of the data to
    the surface), energy (U of eq. 15), c, iterations, converged, params (n, 2),
    distances (n,), gcv (dict when c="gcv"), and more (docs/fitting.md).
    """
    start = time.perf_counter()
    # One BLAS thread: the fit's dense algebra is small (a 10x10 bicubic step: a 300 x 300
    # band of width 100; the plane's SVD and projections of the data), and OpenBLAS's
    # threads, spinning after each call, took another core: 0.25 s of CPU for a 20,000-point
    # fit of 0.15 s. Even GCV's largest dense problem (a 1600 x 1600 generalized
    # eigendecomposition) ran no faster on two threads of this 2-core machine.
    with one_blas_thread():
        return _fit(points, poles, degree, mode, options, start)


def _fit(points, poles, degree, mode, options, start):
    """fit_surface once its BLAS threads are set."""
    opts = _options(options)
    if mode not in ("approximate", "interpolate"):
        raise FitError("mode: must be 'approximate' or 'interpolate', got %r" % (mode,))
    counts, degrees = check_net(poles, degree)
    xyz = as_points(points)
    sheet = _sheet(xyz, counts, degrees, opts)
    material = thin_plate_material(sheet.lengths, opts["tension"], opts["rigidity"])
    threads = opts["threads"]
    if mode == "interpolate":
        sim, params = interpolate(sheet, xyz, material, threads)
        model, energy, springs, proj = sim.model, float(sim.energy()["potential"]), 0.0, None
        extra = {"c": None, "iterations": 0, "relaxations": 1, "converged": True, "gcv": None}
    else:
        fit, extra = approximate(sheet, xyz, material, opts["c"], opts["max_iterations"], opts["tolerance"],
                                 opts["follow"], threads, {"trace": opts["gcv_trace"], "probes": opts["gcv_probes"],
                                                           "rounds": opts["gcv_rounds"]})
        model, params, energy = fit.model, fit.params, fit.deformation_energy()
        springs, proj = None, fit.projection
    if proj is None:
        proj = closest_points(model, xyz, previous=params, threads=threads)
    dist = proj["distance"]
    if springs is None:
        springs = 0.5 * extra["c"] * float(np.sum(dist ** 2))
    report = {
        "mode": mode, "points": int(xyz.shape[0]), "poles": counts, "degree": degrees,
        "rms": float(np.sqrt(np.mean(dist ** 2))), "max": float(dist.max()),
        "energy": energy, "spring_energy": springs,
        "params": proj["params"], "distances": dist, "time": 0.0,
    }
    report.update(extra)
    face = _face(model)
    report["time"] = time.perf_counter() - start
    return face, report


def _options(options):
    unknown = sorted(set(options) - set(_OPTIONS))
    if unknown:
        raise FitError("fit_surface: unknown option(s) %s; known: %s" % (", ".join(unknown), ", ".join(sorted(_OPTIONS))))
    opts = dict(_OPTIONS)
    opts.update(options)
    c = opts["c"]
    if isinstance(c, str):
        if c.lower() != "gcv":
            raise FitError("c: a spring constant > 0 or 'gcv', got %r" % c)
        opts["c"] = "gcv"
    else:
        opts["c"] = _positive(c, "c")
    opts["tension"] = _nonnegative(opts["tension"], "tension")
    opts["margin"] = _nonnegative(opts["margin"], "margin")
    opts["rigidity"] = _positive(opts["rigidity"], "rigidity")
    opts["tolerance"] = _positive(opts["tolerance"], "tolerance")
    for name in ("max_iterations", "gcv_probes", "gcv_rounds"):
        if isinstance(opts[name], bool) or not isinstance(opts[name], (int, np.integer)) or opts[name] < 1:
            raise FitError("%s: expected a positive integer, got %r" % (name, opts[name]))
    threads = opts["threads"]
    # One thread unless asked: with numpy's BLAS threads alongside, OpenMP threads that spin
    # between parallel regions made a 20,000-point fit slower on 2 cores (0.52 s against 0.29 s).
    # Points and cells are independent: the result does not depend on the thread count.
    opts["threads"] = 1 if threads is None else int(threads)
    if opts["threads"] < 1:
        raise FitError("threads: must be at least 1")
    return opts


def _positive(x, name):
    v = _number(x, name)
    if not v > 0:
        raise FitError("%s: must be > 0, got %g" % (name, v))
    return v


def _nonnegative(x, name):
    v = _number(x, name)
    if v < 0:
        raise FitError("%s: must be >= 0, got %g" % (name, v))
    return v


def _number(x, name):
    try:
        v = float(x)
    except (TypeError, ValueError):
        raise FitError("%s: expected a number, got %r" % (name, x)) from None
    if not np.isfinite(v):
        raise FitError("%s: must be finite, got %r" % (name, x))
    return v


def _sheet(xyz, counts, degrees, opts):
    sheet = plane_sheet(xyz, counts, degrees, opts["margin"]) if opts["initial"] is None else \
        face_sheet(opts["initial"], counts, degrees)
    params = opts["params"]
    if params is not None:
        try:
            params = np.array(params, dtype=float)
        except (TypeError, ValueError):
            raise FitError("params: expected an (n, 2) array of numbers") from None
        if params.shape != (xyz.shape[0], 2):
            raise FitError("params: expected shape (%d, 2), got %s" % (xyz.shape[0], params.shape))
        if not np.all(np.isfinite(params)) or params.min() < 0 or params.max() > 1:
            raise FitError("params: every (u, v) must lie in [0, 1] x [0, 1]")
        sheet = Sheet(sheet.model, sheet.lengths, params, sheet.frame)
    elif opts["initial"] is not None:
        sheet.params = closest_points(sheet.model, xyz, threads=opts["threads"])["params"]
        sheet.nearest = True
    return sheet


def _face(model):
    import Part
    return Part.Face(model.to_part())
