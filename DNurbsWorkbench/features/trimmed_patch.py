# SPDX-License-Identifier: GPL-3.0-or-later
"""The trimmed D-NURBS patch feature: ``dn.makeTrimmedPatch(face_obj, loops)`` (API.md §3).

A ``Part::FeaturePython`` made from a face of another object and trimming
loops in that face's parameter plane (§7.2, Fig. 1): the face's own loops,
sketches (any objects with closed planar wires) mapped onto the domain, or
curves given to ``makeTrimmedPatch`` (stored exactly in ``LoopData``). The
material outside the loops is cut away; material, springs and solver settings
are the sculpt feature's properties, and every recompute relaxes the patch and
outputs the trimmed face. Editing the source face, a loop sketch or any
property recomputes it.
"""

import json

import FreeCAD

from ._checks import require_numbers
from ._errors import feature_errors
from ._properties import PropertyTable
from ._solver import require_solver
from ._state import StateMixin
from .sculpt import PROPERTIES as SCULPT_PROPERTIES
from .sculpt import WEIGHT_MODES, check_material, read_springs

MAPPINGS = ["Parameters", "Unit square"]
LEAF_RULES = ["Slices", "Points", "Triangles"]
HOLDS = ["Free", "Outer loop", "All loops"]
_SHARED = ("Mass", "Damping", "TensionU", "TensionV", "RigidityUU", "RigidityUV", "RigidityVV",
           "SpringU", "SpringV", "SpringTarget", "SpringStiffness", "SpringSpread", "Weights",
           "Tolerance", "MaxSteps")

# (type, name, group, tooltip, default) of every property; the material, springs and
# solver entries are the sculpt feature's (features/sculpt.py).
PROPERTIES = (
    ("App::PropertyLinkSub", "Source", "Base",
     "The face (of another object) to trim: a B-spline face, or any face convertible exactly", None),
    ("App::PropertyLinkList", "Loops", "Base",
     "Sketches (or other objects with closed planar wires) drawn in the face's parameter "
     "plane: the largest wire is the outer loop, the others are holes. Empty: the loops "
     "given to makeTrimmedPatch, or else the face's own", []),
    ("App::PropertyEnumeration", "LoopMapping", "Base",
     "How sketch coordinates become parameters: Parameters (x, y are u, v) or Unit square "
     "(the sketch's [0, 1] x [0, 1] covers the whole domain)", "Parameters"),
    ("App::PropertyString", "LoopData", "Base",
     "Loops given as curves to makeTrimmedPatch (exact NURBS, JSON); used when Loops is empty",
     ""),
    ("App::PropertyEnumeration", "HoldLoops", "Boundary",
     "Keep the surface where it is along the outer loop (or all loops); the inside deforms",
     "Outer loop"),
    ("App::PropertyIntegerList", "FixedControlPoints", "Boundary",
     "Control points (row-major index i * NbVPoles + j) that stay where they are", []),
    ("App::PropertyFloat", "LoopTolerance", "Trim",
     "Largest distance (parameter units) between a loop and the polygon that classifies "
     "quadrature points; 0: 1e-7 of the domain", 0.0),
    ("App::PropertyIntegerConstraint", "QuadratureDepth", "Trim",
     "Levels of 2 x 2 subdivision of the elements a loop cuts", (1, 0, 8, 1)),
    ("App::PropertyEnumeration", "LeafRule", "Trim",
     "Quadrature in cut cells: Slices (accurate), Points (the paper's: drop the Gauss points "
     "outside), Triangles (exact on the polygons, slow)", "Slices"),
    ("App::PropertyFloat", "Ghost", "Trim",
     "Density of the trimmed-away part of cut elements relative to the material (keeps "
     "control points that barely touch the material in place); 0 is the paper's zero", 1e-6),
) + tuple(p for p in SCULPT_PROPERTIES if p[1] in _SHARED) + (
    ("App::PropertyString", "Status", "Status", "What the last recompute did (read-only)", ""),
)
_ENUMERATIONS = {"LoopMapping": MAPPINGS, "LeafRule": LEAF_RULES, "HoldLoops": HOLDS,
                 "Weights": WEIGHT_MODES}


class DNurbsTrimmedPatch(PropertyTable, StateMixin):
    """Proxy of the trimmed patch feature; the work is in ``geometry.trim``."""

    properties = PROPERTIES
    enumerations = _ENUMERATIONS
    hidden = ("LoopData",)

    def execute(self, obj):
        with feature_errors(obj, status_property="Status"):
            face, info = compute(obj)
        obj.Shape = face
        obj.Status = status_text(info)


# --- reading the properties -------------------------------------------------------------

def source_face(obj):
    """The Source sub-element as a Part.Face; ValueError says what is missing."""
    if obj.Source is None:
        raise ValueError(f"{obj.Label}: no Source face is set")
    source, subs = obj.Source
    sub = subs[0] if subs else ""
    shape = getattr(source, "Shape", None)
    if shape is None or shape.isNull():
        raise ValueError(f"{obj.Label}: {source.Label} has no shape")
    if not sub.startswith("Face"):
        raise ValueError(f"{obj.Label}: choose a face of {source.Label} (Source sub-element, "
                         f"e.g. Face1; got {sub!r})")
    try:
        return shape.getElement(sub)
    except Exception:  # FreeCAD raises a bare Part.OCCError or ValueError here
        raise ValueError(f"{obj.Label}: {source.Label} has no {sub} (it has {len(shape.Faces)} "
                         "faces; its topology may have changed upstream)") from None


def read_loops(obj, face, domain):
    """The trimming loops the properties describe (see the Loops tooltip)."""
    from ..geometry import trim

    if obj.Loops:
        loops = []
        mapping = obj.LoopMapping.lower()
        for sketch in obj.Loops:
            loops += trim.sketch_loops(sketch, domain=domain, mapping=mapping)
        return outer_first(loops)
    if obj.LoopData:
        try:
            return json.loads(obj.LoopData)
        except ValueError:
            raise ValueError(f"{obj.Label}: LoopData is not valid loop data") from None
    return trim.face_loops(face)


def outer_first(loops):
    """Loops from several sketches: the one enclosing the largest area first."""
    from ..geometry._trim_flatten import loop_polygon, signed_area

    areas = [abs(signed_area(loop_polygon(loop, 1e-3 * _extent(loop)))) for loop in loops]
    order = sorted(range(len(loops)), key=lambda k: -areas[k])
    return [loops[k] for k in order]


def _extent(loop):
    import numpy as np

    poles = np.vstack([np.asarray(piece["poles"]) for piece in loop])
    return max(float(np.ptp(poles[:, 0])), float(np.ptp(poles[:, 1])), 1e-300)


def compute(obj):
    """(face, report) of the feature's properties; ValueError names a bad property."""
    from ..geometry import trim

    solver = require_solver()
    face = source_face(obj)
    model, _ = trim.surface_model(face)
    (u0, u1), (v0, v1) = model.domain(0), model.domain(1)
    loops = read_loops(obj, face, ((u0, v0), (u1, v1)))
    check_material(obj, True)
    springs = read_springs(obj, model.to_part(), True)
    if obj.SpringSpread != 0.0:
        raise ValueError(f"{obj.Label}: SpringSpread must be 0 for a trimmed patch (Gaussian "
                         "springs would reach outside the trim)")
    require_numbers(obj, {"LoopTolerance": ">= 0", "Ghost": "in [0, 1)"})
    bad = [i for i in obj.FixedControlPoints if not 0 <= i < model.ncp]
    if bad:
        raise ValueError(f"{obj.Label}: FixedControlPoints {bad} out of range (the net has "
                         f"{model.ncp} control points)")
    material = solver.Material(mass=obj.Mass, damping=obj.Damping,
                               tension=(obj.TensionU, obj.TensionV),
                               rigidity=(obj.RigidityUU, obj.RigidityUV, obj.RigidityVV))
    hold = {"Free": None, "Outer loop": "outer", "All loops": "all"}[obj.HoldLoops]
    try:
        return trim.trimmed_patch(
            model, loops, springs=springs, fix=list(obj.FixedControlPoints), hold=hold,
            relax=True, material=material, weights=obj.Weights.lower(),
            relax_tolerance=obj.Tolerance, max_steps=obj.MaxSteps,
            tolerance=obj.LoopTolerance or None, depth=obj.QuadratureDepth,
            leaf=obj.LeafRule.lower(), ghost=obj.Ghost, report=True)
    except trim.TrimError as error:
        raise ValueError(f"{obj.Label}: {error}") from None


def status_text(info):
    t = info["trim"]
    solved = info.get("solver", {})
    return (f"equilibrium after {solved.get('steps', 0)} step(s), residual "
            f"{solved.get('residual', 0.0):.2g}; {len(t['polygon_vertices'])} loop(s), "
            f"{t['elements_cut']} cut, {t['elements_inside']} inside and {t['elements_outside']} "
            f"outside elements, {t['quadrature_points']} quadrature points; "
            f"{t['active_control_points']} control points carry material, "
            f"{t['outside_control_points']} held outside")


# --- the make function ---------------------------------------------------------------

def loop_data(loops):
    """JSON text of curve loops (converted exactly now; chained and checked on recompute,
    where the domain's scale is known), for LoopData."""
    from ..geometry._trim_errors import loop_name
    from ..geometry._trim_loops import curves_of

    pieces = [curves_of(item, loop_name(i)) for i, item in enumerate(loops)]
    return json.dumps([[{"poles": piece["poles"].tolist(), "weights": piece["weights"].tolist(),
                         "knots": list(map(float, piece["knots"])), "degree": int(piece["degree"]),
                         "periodic": False} for piece in loop] for loop in pieces])


def makeTrimmedPatch(face_obj, loops=None, sub_element=None, name="TrimmedPatch"):
    """A trimmed D-NURBS patch feature of a face of ``face_obj``.

    Parameters
    ----------
    face_obj : App.DocumentObject, or (object, "FaceN")
        The object holding the face to trim.
    loops : list, optional
        Document objects (sketches with closed wires in the face's parameter plane;
        they are linked, so editing them recomputes the patch), or curves
        (Part.Geom2d, dn.solver.Curve, (k, 2) polygons; outer loop first, stored
        exactly), or None for the face's own loops.
    sub_element : str, optional
        "Face2", ...; by default the object's only face.
    name : str

    Returns the new ``Part::FeaturePython``, recomputed once (see docs/trimming.md).
    """
    if isinstance(face_obj, (tuple, list)):
        face_obj, sub_element = face_obj[0], face_obj[1]
    if face_obj is None or not hasattr(face_obj, "Shape"):
        raise ValueError("makeTrimmedPatch: the source must be a document object with a face")
    if sub_element is None:
        if len(face_obj.Shape.Faces) != 1:
            raise ValueError(f"makeTrimmedPatch: {face_obj.Label} has {len(face_obj.Shape.Faces)} "
                             "faces; say which one, e.g. makeTrimmedPatch(obj, loops, 'Face2')")
        sub_element = "Face1"
    linked, data = [], ""
    if loops:
        if all(hasattr(item, "Document") and hasattr(item, "Shape") for item in loops):
            linked = list(loops)
        elif any(hasattr(item, "Document") for item in loops):
            raise ValueError("makeTrimmedPatch: give loops either as document objects "
                             "(sketches) or as curves, not both")
        else:
            data = loop_data(loops)
    require_solver()
    doc = face_obj.Document
    obj = doc.addObject("Part::FeaturePython", name)
    DNurbsTrimmedPatch(obj)
    obj.Source = (face_obj, [sub_element])
    obj.Loops = linked
    obj.LoopData = data
    if FreeCAD.GuiUp:
        from ..gui.trim_view_provider import ViewProviderDNurbsTrimmedPatch

        ViewProviderDNurbsTrimmedPatch(obj.ViewObject)
        face_obj.ViewObject.Visibility = False
        for sketch in linked:
            sketch.ViewObject.Visibility = False
    obj.recompute()
    return obj
