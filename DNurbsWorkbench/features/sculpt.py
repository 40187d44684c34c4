# SPDX-License-Identifier: GPL-3.0-or-later
"""The D-NURBS surface (or curve) feature: ``dn.makeSculpt(obj)`` (shared/API.md §3).

A ``Part::FeaturePython`` made from a B-spline face or edge of another object.
Its material, boundary conditions and springs are properties; every recompute
converts the source (the rest shape), relaxes it to equilibrium with the solver
and outputs a ``Part.BSplineSurface`` face (or ``Part.BSplineCurve`` edge).
Editing the source or any property recomputes it.
"""

import FreeCAD

from ._checks import require_number
from ._errors import FeatureFailure, feature_errors
from ._properties import EDITOR_HIDDEN, EDITOR_NORMAL, PropertyTable
from ._sculpt_relax import CURVE_SIDES, ROWS_HELD, SURFACE_SIDES, SculptSetup, relax
from ._solver import require_solver
from ._state import StateMixin

BOUNDARY_CHOICES = list(ROWS_HELD)  # "Free", "Fixed", "Fixed with tangent"
WEIGHT_MODES = ["Frozen", "Dynamic"]
SURFACE_ONLY = ("TensionV", "RigidityUV", "RigidityVV", "BoundaryVMin", "BoundaryVMax",
                "SpringV")

# (type, name, group, tooltip, default) of every property; defaults are plain values.
PROPERTIES = (
    ("App::PropertyLinkSub", "Source", "Base",
     "The B-spline face or edge (of another object) the D-NURBS starts from", None),
    ("App::PropertyFloat", "Mass", "Material",
     "Mass density mu per unit parameter area (eq. 12); shapes the motion, not the equilibrium",
     1.0),
    ("App::PropertyFloat", "Damping", "Material",
     "Damping density gamma per unit parameter area (eq. 14); shapes the motion, "
     "not the equilibrium", 1.0),
    ("App::PropertyFloat", "TensionU", "Material",
     "Tension alpha11 (eq. 15): resistance to stretching along u, relative to the springs' "
     "stiffness (for a curve: its tension alpha)", 1.0),
    ("App::PropertyFloat", "TensionV", "Material",
     "Tension alpha22 (eq. 15): resistance to stretching along v", 1.0),
    ("App::PropertyFloat", "RigidityUU", "Material",
     "Rigidity beta11 (eq. 15): resistance to bending along u (for a curve: its rigidity beta)",
     0.01),
    ("App::PropertyFloat", "RigidityUV", "Material",
     "Rigidity beta12 (eq. 15): resistance to twisting", 0.01),
    ("App::PropertyFloat", "RigidityVV", "Material",
     "Rigidity beta22 (eq. 15): resistance to bending along v", 0.01),
    ("App::PropertyEnumeration", "BoundaryUMin", "Boundary",
     "The side u = u min: Free, Fixed (its control points stay), or Fixed with tangent "
     "(two rows stay)", "Fixed"),
    ("App::PropertyEnumeration", "BoundaryUMax", "Boundary", "The side u = u max", "Fixed"),
    ("App::PropertyEnumeration", "BoundaryVMin", "Boundary", "The side v = v min", "Fixed"),
    ("App::PropertyEnumeration", "BoundaryVMax", "Boundary", "The side v = v max", "Fixed"),
    ("App::PropertyFloatList", "SpringU", "Springs",
     "Parameter u of each spring's material point (inside the source's parameter range)", []),
    ("App::PropertyFloatList", "SpringV", "Springs", "Parameter v of each spring's material point",
     []),
    ("App::PropertyVectorList", "SpringTarget", "Springs",
     "Where each spring pulls its material point to (mm, the source's coordinates)", []),
    ("App::PropertyFloatList", "SpringStiffness", "Springs",
     "Stiffness of each spring (eq. 19), relative to the tension and rigidity", []),
    ("App::PropertyFloat", "SpringSpread", "Springs",
     "Width in parameter units of the Gaussian over which every spring acts (0: at a point)",
     0.0),
    ("App::PropertyEnumeration", "Weights", "Solver",
     "Frozen: the weights stay those of the source (a direct solve); Dynamic: they are "
     "degrees of freedom too (section 5.4)", "Frozen"),
    ("App::PropertyFloat", "Tolerance", "Solver", "Residual at which relaxation stops", 1e-9),
    ("App::PropertyInteger", "MaxSteps", "Solver", "Most relaxation steps before giving up",
     100000),
    ("App::PropertyString", "Status", "Status", "What the last recompute did (read-only)", ""),
)


ENUMERATIONS = dict({row[1]: BOUNDARY_CHOICES for row in PROPERTIES
                     if row[1].startswith("Boundary")}, Weights=WEIGHT_MODES)


class DNurbsSculpt(PropertyTable, StateMixin):
    """Proxy of the D-NURBS surface/curve feature; the work is in ``_sculpt_relax``."""

    properties = PROPERTIES
    enumerations = ENUMERATIONS

    def execute(self, obj):
        with feature_errors(obj, status_property="Status"):
            setup = read_setup(obj)
            geometry, report = relax(setup, require_solver())
            if not report["converged"]:
                raise FeatureFailure(
                    f"{obj.Label}: no equilibrium after {report['steps']} steps (residual "
                    f"{report['residual']:.3g}); raise MaxSteps or Tolerance, or use Weights = Frozen")
        obj.Shape = geometry.toShape()
        obj.Status = status_text(report)

    def onChanged(self, obj, prop):
        # onChanged also fires while __init__ adds the properties: wait for the last one.
        if prop == "Source" and "Status" in obj.PropertiesList:
            geometry, _ = linked_geometry(obj)
            if geometry is not None:
                show_properties_for(obj, hasattr(geometry, "NbUPoles"))


def show_properties_for(obj, is_surface):
    """Hide what a curve does not have; show it again for a surface."""
    for name in SURFACE_ONLY:
        obj.setEditorMode(name, EDITOR_NORMAL if is_surface else EDITOR_HIDDEN)


# --- reading and checking the properties ----------------------------------------------

def linked_geometry(obj):
    """(geometry, description) of the Source sub-element, or (None, reason) if unusable."""
    if obj.Source is None:
        return None, "no Source object is set"
    source, subs = obj.Source
    sub = subs[0] if subs else ""
    shape = getattr(source, "Shape", None)
    if shape is None or shape.isNull():
        return None, f"{source.Label} has no shape"
    if not sub:
        return None, f"{source.Label}: choose one of its faces or edges (Source sub-element)"
    try:
        element = shape.getElement(sub)
    except Exception:  # FreeCAD raises a bare Part.OCCError or ValueError here
        faces, edges = len(shape.Faces), len(shape.Edges)
        return None, (f"{source.Label} has no {sub} (it has {faces} faces and {edges} edges; "
                      "its topology may have changed upstream)")
    name = f"{source.Label}.{sub}"
    if sub.startswith("Face"):
        geometry, wanted = element.Surface, "BSplineSurface"
        whole = geometry.bounds() if hasattr(geometry, "bounds") else None
        used = tuple(element.ParameterRange)
    elif sub.startswith("Edge"):
        geometry, wanted = element.Curve, "BSplineCurve"
        whole = (geometry.FirstParameter, geometry.LastParameter)
        used = tuple(element.ParameterRange)
    else:
        return None, f"{name} is neither a face nor an edge"
    if type(geometry).__name__ != wanted:
        return None, (f"{name} is a {type(geometry).__name__}, not a B-spline; convert it "
                      "first (Part > Convert to NURBS) or choose a B-spline face or edge")
    holes = sub.startswith("Face") and len(element.Wires) > 1
    if holes or (whole is not None and any(abs(a - b) > 1e-9 for a, b in zip(whole, used))):
        return None, (f"{name} is trimmed (parameter range {used} of {whole}); "
                      "sculpting needs an untrimmed face or edge")
    return geometry, name


def read_setup(obj):
    """The properties of ``obj`` as a checked SculptSetup; ValueError names what is wrong."""
    geometry, described = linked_geometry(obj)
    if geometry is None:
        raise ValueError(f"{obj.Label}: {described}")
    is_surface = hasattr(geometry, "NbUPoles")
    check_material(obj, is_surface)
    if is_surface:
        material = {"mass": obj.Mass, "damping": obj.Damping,
                    "tension": (obj.TensionU, obj.TensionV),
                    "rigidity": (obj.RigidityUU, obj.RigidityUV, obj.RigidityVV)}
    else:
        material = {"mass": obj.Mass, "damping": obj.Damping, "tension": obj.TensionU,
                    "rigidity": obj.RigidityUU}
    sides = SURFACE_SIDES if is_surface else CURVE_SIDES
    boundary = {side: getattr(obj, "Boundary" + side) for side in sides}
    return SculptSetup(geometry.copy(), material, boundary, read_springs(obj, geometry, is_surface),
                       spread=obj.SpringSpread, weights=obj.Weights.lower(),
                       tolerance=obj.Tolerance, max_steps=obj.MaxSteps)


def check_material(obj, is_surface):
    require_number(obj, "Mass", "> 0")
    require_number(obj, "Damping", ">= 0")
    densities = ["TensionU", "RigidityUU"]
    if is_surface:
        densities += ["TensionV", "RigidityUV", "RigidityVV"]
    for name in densities:
        require_number(obj, name, ">= 0")
    if not any(getattr(obj, name) > 0 for name in densities):
        raise ValueError(f"{obj.Label}: at least one of {', '.join(densities)} must be > 0 "
                         "(with no tension and no rigidity the shape has no equilibrium)")
    require_number(obj, "SpringSpread", ">= 0")
    require_number(obj, "Tolerance", "> 0")
    if obj.MaxSteps < 1:
        raise ValueError(f"{obj.Label}: MaxSteps must be >= 1 (it is {obj.MaxSteps})")


def read_springs(obj, geometry, is_surface):
    """[(u, v, (x, y, z), stiffness)] from the four spring lists, each checked."""
    count = len(obj.SpringU)
    lengths = {"SpringU": count, "SpringTarget": len(obj.SpringTarget),
               "SpringStiffness": len(obj.SpringStiffness)}
    if is_surface:
        lengths["SpringV"] = len(obj.SpringV)
    if len(set(lengths.values())) > 1:
        listed = ", ".join(f"{name} has {n}" for name, n in lengths.items())
        raise ValueError(f"{obj.Label}: the spring lists must have one entry per spring ({listed})")
    if is_surface:
        u0, u1, v0, v1 = geometry.bounds()
    else:
        u0, u1, v0, v1 = geometry.FirstParameter, geometry.LastParameter, 0.0, 0.0
    springs = []
    for k in range(count):
        u = obj.SpringU[k]
        v = obj.SpringV[k] if is_surface else 0.0
        stiffness = obj.SpringStiffness[k]
        inside = u0 <= u <= u1 and (not is_surface or v0 <= v <= v1)
        if not inside:
            where = f"u={u:g}, v={v:g}" if is_surface else f"u={u:g}"
            domain = (f"u in [{u0:g}, {u1:g}], v in [{v0:g}, {v1:g}]" if is_surface
                      else f"u in [{u0:g}, {u1:g}]")
            raise ValueError(f"{obj.Label}: spring {k + 1} at ({where}) lies outside the "
                             f"parameter domain ({domain})")
        if not stiffness > 0:
            raise ValueError(f"{obj.Label}: spring {k + 1} has stiffness {stiffness:g}; "
                             "it must be > 0")
        target = obj.SpringTarget[k]
        springs.append((u, v, (target.x, target.y, target.z), stiffness))
    return springs


def status_text(report):
    moved = ""
    if report["gaps_before"]:
        before = max(report["gaps_before"])
        after = max(report["gaps_after"])
        moved = f"; largest spring gap {before:.3g} mm -> {after:.3g} mm"
    notes = "".join(f"; {note}" for note in report["notes"])
    return (f"equilibrium after {report['steps']} step(s), residual {report['residual']:.2g}"
            f"{moved}{notes}")


# --- the make function ---------------------------------------------------------------

def default_sub_element(source):
    """The only face of ``source``, else its only edge; None when that is ambiguous."""
    shape = getattr(source, "Shape", None)
    if shape is None or shape.isNull():
        return None
    if len(shape.Faces) == 1:
        return "Face1"
    if not shape.Faces and len(shape.Edges) == 1:
        return "Edge1"
    return None


def makeSculpt(source, sub_element=None, name="Sculpt"):
    """A D-NURBS surface (or curve) feature relaxed from ``source``'s B-spline face or edge.

    Parameters
    ----------
    source : App.DocumentObject
        An object whose Shape holds the B-spline face or edge to start from.
    sub_element : str, optional
        "Face2", "Edge5", ...; by default the object's only face (or only edge).
    name : str
        Name of the new object.

    Returns the new ``Part::FeaturePython``, recomputed once. Springs, boundary
    and material are its properties (see docs/features.md).
    """
    if source is None or not hasattr(source, "Shape"):
        raise ValueError("makeSculpt: the source must be a document object with a shape")
    if sub_element is None:
        sub_element = default_sub_element(source)
        if sub_element is None:
            raise ValueError(f"makeSculpt: {source.Label} has several faces or edges; "
                             "say which one, e.g. makeSculpt(obj, 'Face2')")
    require_solver()
    doc = source.Document
    obj = doc.addObject("Part::FeaturePython", name)
    DNurbsSculpt(obj)
    obj.Source = (source, [sub_element])
    if FreeCAD.GuiUp:
        from ..gui.sculpt_view_provider import ViewProviderDNurbsSculpt

        ViewProviderDNurbsSculpt(obj.ViewObject)
        source.ViewObject.Visibility = False
    obj.recompute()
    return obj
