# SPDX-License-Identifier: GPL-3.0-or-later
"""Trimmed D-NURBS patches (§7.2, Fig. 1): ``dn.trimmed_patch(surface, loops, **options)``.

A trimmed patch is a D-NURBS surface whose material (mass, damping, tension,
rigidity) is zero outside trimming loops drawn in its parameter plane, like a
sheet cut out with scissors: only the material inside deforms and resists,
and only the inside is output, as a trimmed ``Part.Face``.

Loops (outer first, then holes) may be ``Part.Geom2d`` curves, D-NURBS curves
(``dn.solver.Curve``, z = 0), 2D curve dicts, (k, 2) polygons, the loops of an
existing face (``face_loops``) or a sketch mapped onto the domain
(``sketch_loops``). See docs/trimming.md.
"""

import numpy as np

from ._trim_errors import TrimError
from ._trim_model import DEFAULT_DEPTH, DEFAULT_GHOST, TrimmedModel
from ._trim_sketch import face_loops, sketch_loops

__all__ = ["trimmed_patch", "trimmed_model", "TrimmedModel", "TrimError", "face_loops",
           "sketch_loops", "surface_model", "DEFAULT_MATERIAL"]

DEFAULT_MATERIAL = {"mass": 1.0, "damping": 1.0, "tension": (1.0, 1.0),
                    "rigidity": (0.01, 0.01, 0.01)}


def surface_model(surface):
    """(dn.solver.Surface, loops of the face or None) of a surface given as a
    ``dn.solver.Surface``, a Part surface or a ``Part.Face``."""
    import Part

    from .. import convert, solver

    if isinstance(surface, solver.Surface):
        return surface.copy(), None
    surface_base = next(c for c in Part.Plane.__mro__ if c.__name__ == "GeometrySurface")
    if not isinstance(surface, (Part.Face, surface_base)):
        raise TrimError(f"surface: expected a Part.BSplineSurface, another Part surface, a "
                        f"Part.Face or a dn.solver.Surface, got {type(surface).__name__}")
    try:
        arrays = convert.surface_arrays(surface, loops=False, max_degree=convert.SOLVER_MAX_DEGREE)
    except convert.ConversionError as error:
        raise TrimError(f"surface: {error}") from None
    model = solver.Surface(arrays["poles"], arrays["weights"], arrays["knots_u"], arrays["knots_v"],
                           arrays["degree_u"], arrays["degree_v"], arrays["periodic_u"],
                           arrays["periodic_v"])
    return model, (surface if isinstance(surface, Part.Face) else None)


def trimmed_model(surface, loops=None, **options):
    """A ``TrimmedModel`` of ``surface`` (see ``surface_model``); ``loops`` default
    to the face's own when ``surface`` is a face."""
    model, face = surface_model(surface)
    if loops is None:
        if face is None:
            raise TrimError("loops: give the trimming loops (outer first), or pass a face whose "
                            "own loops trim it")
        loops = face_loops(face)
    return TrimmedModel(model, loops, **options)


def trimmed_patch(surface, loops=None, springs=(), fix=(), hold=None, constraints=None, force=None,
                  material=None, weights="frozen", steps=None, dt=0.01, relax_tolerance=1e-9,
                  max_steps=100000, tolerance=None, depth=DEFAULT_DEPTH, leaf="slices",
                  quadrature=None, ghost=DEFAULT_GHOST, threads=1, relax=None, report=False):
    """The trimmed (and, with forces, deformed) D-NURBS patch as a valid ``Part.Face``.

    Parameters
    ----------
    surface : Part.BSplineSurface, other Part surface, Part.Face or dn.solver.Surface
        The patch; a face also brings its own loops.
    loops : list, optional
        Closed loops in the surface's (u, v), outer first, then holes (see the
        module docstring). Default: the loops of ``surface`` when it is a face.
    springs : list of (u, v, target (3,), stiffness)
        Hookean springs from material points inside the trim to targets (eq. 19).
    fix : list of int
        Control points (flat, row-major ``i * nv + j``) to hold where they are.
    hold : None, "outer" or "all"
        Keep the surface where it is along the outer loop (or every loop): point
        constraints about three per element side the loop crosses.
    constraints : callable, optional
        ``constraints(c)`` may add any constraint to the ``dn.solver.Constraints``
        ``c`` (points, normals, linear rows) before the simulation is built.
    force : (3,) array_like, optional
        A constant force density over the material (gravity, a uniform load).
    material : dn.solver.Material, optional
        Default: mass 1, damping 1, tension (1, 1), rigidity (0.01, 0.01, 0.01).
    weights : "frozen" or "dynamic"
    steps : int, optional
        Simulate this many time steps of ``dt`` from rest (the paper's dynamic
        deformation) instead of relaxing to static equilibrium.
    relax_tolerance, max_steps : relaxation to equilibrium.
    tolerance, depth, leaf, quadrature, ghost, threads : trimming options (``TrimmedModel``).
    relax : bool, optional
        Simulate even without loads or constraints (the energy of eq. (15) is not
        measured from the input shape); default: only when something acts.
    report : bool
        Also return a dict: the trimming statistics, the solver's report,
        ``energy`` (the simulation's energies) and the final ``model``.

    Returns
    -------
    Part.Face, or (Part.Face, dict) with ``report=True``.
    """
    from .. import solver

    trim = trimmed_model(surface, loops, tolerance=tolerance, depth=depth, leaf=leaf,
                         quadrature=quadrature, ghost=ghost, threads=threads)
    info = {"trim": trim.statistics()}
    springs = list(springs)
    deform = relax if relax is not None else (
        bool(springs) or force is not None or steps is not None or constraints is not None
        or hold is not None or len(fix) > 0)
    model = trim.model
    if deform:
        if material is None:
            material = solver.Material(**DEFAULT_MATERIAL)
        c = trim.constraints(weights)
        if len(fix):
            c.fix(np.asarray(fix, dtype=int))
        if hold is not None:
            if hold not in ("outer", "all"):
                raise TrimError(f"hold: must be None, 'outer' or 'all' (got {hold!r})")
            trim.hold_loops(c, hold)
        if constraints is not None:
            constraints(c)
        sim = trim.simulation(material, c, weights=weights, dt=dt, threads=threads)
        for k, (u, v, target, stiffness) in enumerate(springs):
            trim.require_inside(u, v, f"spring {k + 1}")
            sim.add_spring(u, v, target, stiffness)
        if force is not None:
            sim.add_force(force)
        if steps is None and not (springs or len(fix) or hold is not None or constraints is not None):
            raise TrimError("nothing holds the patch: hold a loop (hold='outer'), fix control "
                            "points or add springs (eq. (15) has no minimum for a free patch)")
        if steps is None:
            try:
                info["solver"] = sim.relax(tol=relax_tolerance, max_steps=max_steps)
            except RuntimeError as error:
                raise TrimError(f"the trimmed patch has no equilibrium ({error}); hold a loop or "
                                "control points, or add springs") from None
            if not info["solver"]["converged"]:
                raise TrimError(f"no equilibrium after {info['solver']['steps']} steps (residual "
                                f"{info['solver']['residual']:.3g}, tolerance {relax_tolerance:g}); "
                                "raise the tolerance or max_steps, hold more of the patch, or "
                                "freeze the weights")
        else:
            info["solver"] = sim.step(int(steps))
        info["energy"] = sim.energy()
        model = sim.model
    face = trim.face(model)
    info["model"] = model
    return (face, info) if report else face
