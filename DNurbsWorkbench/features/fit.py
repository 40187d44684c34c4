# SPDX-License-Identifier: GPL-3.0-or-later
"""The surface-fit feature: ``dn.makeFit(points_obj)`` (shared/API.md §3).

A ``Part::FeaturePython`` whose shape is the D-NURBS surface fitted to the
points of another object (a Points cloud, a Mesh's vertices or a shape's
vertices) by ``geometry.fit.fit_surface`` (paper §7.4). The net, the mode and
the spring constant are properties; what the fit achieved (rms and largest
deviation, energy, the spring constant used) is shown in read-only ones.
Editing the source or any property recomputes it.
"""

import FreeCAD

from ._checks import require_numbers
from ._errors import feature_errors
from ._properties import PropertyTable
from ._solver import require_solver
from ._state import StateMixin

MODES = ["Approximate", "Interpolate"]
RESULTS = ("Rms", "MaxDeviation", "Energy", "ChosenC", "EffectiveParameters", "PointCount",
           "Iterations", "Status")

# (type, name, group, tooltip, default) of every property.
PROPERTIES = (
    ("App::PropertyLink", "Source", "Base",
     "The object whose points are fitted: a Points cloud, a Mesh (its vertices) or a shape "
     "(its vertices)", None),
    ("App::PropertyLinkSub", "InitialFace", "Base",
     "Optional face to start from instead of the data's best-fit plane", None),
    ("App::PropertyInteger", "PolesU", "Net", "Control points along u", 7),
    ("App::PropertyInteger", "PolesV", "Net", "Control points along v", 7),
    ("App::PropertyInteger", "DegreeU", "Net", "Degree along u (1 to 5)", 2),
    ("App::PropertyInteger", "DegreeV", "Net", "Degree along v (1 to 5)", 2),
    ("App::PropertyEnumeration", "Mode", "Fit",
     "Approximate: springs from each point to its nearest material point (eq. 19); "
     "Interpolate: the surface of least energy through every point", "Approximate"),
    ("App::PropertyFloat", "SpringConstant", "Fit",
     "Spring constant c relative to the sheet's thin-plate rigidity (a pure number: larger "
     "fits closer)", 1.0e5),
    ("App::PropertyBool", "ChooseByGCV", "Fit",
     "Choose the spring constant by generalized cross-validation instead", False),
    ("App::PropertyFloat", "Tension", "Fit",
     "Membrane tension alpha of the sheet, relative to its rigidity (0: a thin plate)", 0.0),
    ("App::PropertyFloat", "Margin", "Fit",
     "How far (a fraction of its sides) the initial sheet extends beyond the data", 0.0),
    ("App::PropertyFloat", "Tolerance", "Solver",
     "Relative change of the data's distances at which the iterations stop", 1e-6),
    ("App::PropertyInteger", "MaxIterations", "Solver", "Most correspondence rounds", 200),
    ("App::PropertyLength", "Rms", "Result", "Root mean square distance of the points to the surface", 0.0),
    ("App::PropertyLength", "MaxDeviation", "Result", "Largest distance of a point to the surface", 0.0),
    ("App::PropertyFloat", "Energy", "Result", "Deformation energy U of the surface (eq. 15)", 0.0),
    ("App::PropertyFloat", "ChosenC", "Result", "The spring constant used (chosen by GCV if asked)", 0.0),
    ("App::PropertyFloat", "EffectiveParameters", "Result",
     "Trace of the influence matrix at the chosen c (GCV only)", 0.0),
    ("App::PropertyInteger", "PointCount", "Result", "Number of points fitted", 0),
    ("App::PropertyInteger", "Iterations", "Result", "Correspondence rounds used", 0),
    ("App::PropertyString", "Status", "Result", "What the last recompute did, or why it failed", ""),
)


class DNurbsFit(PropertyTable, StateMixin):
    """Proxy of the surface-fit feature; the work is in ``geometry.fit``."""

    properties = PROPERTIES
    enumerations = {"Mode": MODES}
    read_only = RESULTS

    def execute(self, obj):
        with feature_errors(obj, status_property="Status"):
            require_solver()
            face, report = fit_from_properties(obj)
        obj.Shape = face
        obj.Rms = report["rms"]
        obj.MaxDeviation = report["max"]
        obj.Energy = report["energy"]
        obj.ChosenC = report["c"] or 0.0
        obj.EffectiveParameters = report["gcv"]["edf"] if report.get("gcv") else 0.0
        obj.PointCount = report["points"]
        obj.Iterations = report["iterations"]
        obj.Status = status_text(report)


def fit_from_properties(obj):
    """(face, report) of fit_surface for the feature's properties; ValueError names the problem."""
    from ..geometry.fit import fit_surface
    if obj.Source is None:
        raise ValueError(f"{obj.Label}: no Source object is set (a Points, Mesh or shape object)")
    check_numbers(obj)
    options = {"tension": obj.Tension, "margin": obj.Margin, "tolerance": obj.Tolerance,
               "max_iterations": obj.MaxIterations}
    if obj.Mode == "Approximate":
        options["c"] = "gcv" if obj.ChooseByGCV else obj.SpringConstant
    initial = initial_face(obj)
    if initial is not None:
        options["initial"] = initial
    try:
        return fit_surface(obj.Source, poles=(obj.PolesU, obj.PolesV), degree=(obj.DegreeU, obj.DegreeV),
                           mode=obj.Mode.lower(), **options)
    except ValueError as error:
        raise type(error)(f"{obj.Label}: {error}") from None


def check_numbers(obj):
    """ValueError naming the first number property out of range."""
    rules = {"Tension": ">= 0", "Margin": ">= 0", "Tolerance": "> 0"}
    if obj.Mode == "Approximate" and not obj.ChooseByGCV:
        rules["SpringConstant"] = "> 0"
    require_numbers(obj, rules)
    if obj.MaxIterations < 1:
        raise ValueError(f"{obj.Label}: MaxIterations must be >= 1 (it is {obj.MaxIterations})")


def initial_face(obj):
    """The InitialFace sub-element as a Part.Face, None when not set."""
    if obj.InitialFace is None:
        return None
    source, subs = obj.InitialFace
    sub = subs[0] if subs else "Face1"
    shape = getattr(source, "Shape", None)
    if shape is None or shape.isNull():
        raise ValueError(f"{obj.Label}: InitialFace {source.Label} has no shape")
    try:
        face = shape.getElement(sub)
    except Exception:  # FreeCAD raises a bare OCC error or ValueError here
        raise ValueError(f"{obj.Label}: InitialFace {source.Label} has no {sub} "
                         f"(it has {len(shape.Faces)} faces)") from None
    if face.ShapeType != "Face":
        raise ValueError(f"{obj.Label}: InitialFace {source.Label}.{sub} is not a face")
    return face


def status_text(report):
    how = ("c chosen by GCV (%s)" % report["gcv"]["trace"]) if report.get("gcv") else \
        ("interpolation" if report["mode"] == "interpolate" else "c = %g" % report["c"])
    done = "converged" if report["converged"] else "stopped at the iteration limit"
    return (f"{report['points']} points, {report['poles'][0]}x{report['poles'][1]} net: rms "
            f"{report['rms']:.4g} mm, max {report['max']:.4g} mm; {how}; {done} after "
            f"{report['iterations']} round(s) in {report['time']:.2f} s")


def makeFit(points_obj, poles=(7, 7), degree=(2, 2), mode="approximate", c=None, name="Fit"):
    """A surface fitted to the points of ``points_obj`` (Points, Mesh or a shape's vertices).

    Parameters
    ----------
    points_obj : App.DocumentObject
        The object holding the data points.
    poles, degree : (int, int)
        The net's size and degrees.
    mode : "approximate" or "interpolate"
    c : float or "gcv", optional
        The spring constant (default 1e5) or "gcv" to choose it.
    name : str
        Name of the new object.

    Returns the new ``Part::FeaturePython``, recomputed once.
    """
    if points_obj is None or not hasattr(points_obj, "Document"):
        raise ValueError("makeFit: expected a document object holding points (Points, Mesh or a shape)")
    if mode not in ("approximate", "interpolate"):
        raise ValueError(f"makeFit: mode must be 'approximate' or 'interpolate', got {mode!r}")
    require_solver()
    doc = points_obj.Document
    obj = doc.addObject("Part::FeaturePython", name)
    DNurbsFit(obj)
    obj.Source = points_obj
    obj.PolesU, obj.PolesV = (int(x) for x in poles)
    obj.DegreeU, obj.DegreeV = (int(x) for x in degree)
    obj.Mode = mode.capitalize()
    if isinstance(c, str):
        if c.lower() != "gcv":
            doc.removeObject(obj.Name)
            raise ValueError(f"makeFit: c must be a number or 'gcv', got {c!r}")
        obj.ChooseByGCV = True
    elif c is not None:
        obj.SpringConstant = float(c)
    if FreeCAD.GuiUp:
        from ..gui.fit_view_provider import ViewProviderDNurbsFit

        ViewProviderDNurbsFit(obj.ViewObject)
    obj.recompute()
    return obj
