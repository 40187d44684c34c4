# SPDX-License-Identifier: GPL-3.0-or-later
"""The free-form deformation feature: ``dn.makeFFD(base)`` (shared/API.md §3).

A ``Part::FeaturePython`` whose Shape is ``Base``'s shape deformed by a D-NURBS
volume (``geometry.ffd``): the lattice, the springs, the held lattice faces and
points and the material are properties. It recomputes when the base changes;
bad input makes it invalid with a message naming the property, and FreeCAD
keeps the last good shape.
"""

import FreeCAD

from ._checks import require_numbers
from ._errors import FeatureFailure, feature_errors
from ._properties import PropertyTable
from ._solver import require_solver
from ._state import StateMixin

FACES = ("xmin", "xmax", "ymin", "ymax", "zmin", "zmax")
AXES = "XYZ"
TENSIONS = ("TensionU", "TensionV", "TensionW")
RIGIDITIES = ("RigidityUU", "RigidityUV", "RigidityUW", "RigidityVV", "RigidityVW", "RigidityWW")

# (type, name, group, tooltip, default) of every property
PROPERTIES = (
    ("App::PropertyLink", "Base", "Base", "The object whose shape is deformed", None),
    ("App::PropertyInteger", "LatticeX", "Lattice", "Control points of the D-NURBS volume along x", 4),
    ("App::PropertyInteger", "LatticeY", "Lattice", "Control points of the D-NURBS volume along y", 4),
    ("App::PropertyInteger", "LatticeZ", "Lattice", "Control points of the D-NURBS volume along z", 4),
    ("App::PropertyInteger", "DegreeX", "Lattice", "B-spline degree of the volume along x (1..3)", 2),
    ("App::PropertyInteger", "DegreeY", "Lattice", "B-spline degree of the volume along y (1..3)", 2),
    ("App::PropertyInteger", "DegreeZ", "Lattice", "B-spline degree of the volume along z (1..3)", 2),
    ("App::PropertyStringList", "HeldFaces", "Constraints",
     "Lattice faces held in place: xmin, xmax, ymin, ymax, zmin, zmax (a held side is not padded, "
     "so the base's own extreme there stays exactly)", []),
    ("App::PropertyVectorList", "HeldPoints", "Constraints",
     "Material points (mm, where they are in the base) held in place", []),
    ("App::PropertyVectorList", "SpringPoint", "Springs",
     "Material point of each spring: where it is in the base (mm, inside the lattice)", []),
    ("App::PropertyVectorList", "SpringTarget", "Springs", "Where each spring pulls its point to (mm)", []),
    ("App::PropertyFloatList", "SpringStiffness", "Springs",
     "Stiffness of each spring (eq. 19), relative to the tension and rigidity", []),
    ("App::PropertyFloat", "Mass", "Material",
     "Mass density mu (eq. 12); shapes the motion (Steps > 0), not the equilibrium", 1.0),
    ("App::PropertyFloat", "Damping", "Material",
     "Damping density gamma (eq. 14); shapes the motion (Steps > 0), not the equilibrium", 1.0),
    ("App::PropertyFloat", "TensionU", "Material", "Resistance to stretching along x (eq. 15, s_u)", 1.0),
    ("App::PropertyFloat", "TensionV", "Material", "Resistance to stretching along y (s_v)", 1.0),
    ("App::PropertyFloat", "TensionW", "Material", "Resistance to stretching along z (s_w)", 1.0),
    ("App::PropertyFloat", "RigidityUU", "Material", "Resistance to bending along x (s_uu)", 0.1),
    ("App::PropertyFloat", "RigidityUV", "Material", "Resistance to twisting in x-y (s_uv)", 0.1),
    ("App::PropertyFloat", "RigidityUW", "Material", "Resistance to twisting in x-z (s_uw)", 0.1),
    ("App::PropertyFloat", "RigidityVV", "Material", "Resistance to bending along y (s_vv)", 0.1),
    ("App::PropertyFloat", "RigidityVW", "Material", "Resistance to twisting in y-z (s_vw)", 0.1),
    ("App::PropertyFloat", "RigidityWW", "Material", "Resistance to bending along z (s_ww)", 0.1),
    ("App::PropertyLength", "Tolerance", "Solver",
     "Largest deviation of the output's faces and edges from the exact deformation; "
     "0: 1e-4 of the lattice size", 0.0),
    ("App::PropertyInteger", "Steps", "Solver",
     "0: static equilibrium; otherwise the motion from rest after this many implicit steps", 0),
    ("App::PropertyFloat", "TimeStep", "Solver", "Length of one step when Steps > 0", 0.01),
    ("App::PropertyString", "Status", "Status", "What the last recompute did (read-only)", ""),
)


class DNurbsFFD(PropertyTable, StateMixin):
    """Proxy of the free-form deformation feature; the work is in ``geometry.ffd``."""

    properties = PROPERTIES

    def execute(self, obj):
        from ..geometry.ffd import FFDFailure, ffd

        with feature_errors(obj, status_property="Status"):
            base = check_base(obj)
            check_numbers(obj)
            require_solver()
            report = {}
            try:
                shape = ffd(base.Shape, report=report, **arguments(obj))
            except FFDFailure as failure:
                raise FeatureFailure(f"{obj.Label}: {failure}") from None
            except ValueError as error:
                raise ValueError(f"{obj.Label}: {error}") from None
        obj.Shape = shape
        obj.Status = status_text(report)


def check_base(obj):
    """The Base object, or ValueError saying what is missing."""
    if obj.Base is None:
        raise ValueError(f"{obj.Label}: no Base object is set")
    shape = getattr(obj.Base, "Shape", None)
    if shape is None or shape.isNull():
        raise ValueError(f"{obj.Label}: {obj.Base.Label} has no shape (meshes: use dn.ffd on the Mesh)")
    return obj.Base


def check_numbers(obj):
    """ValueError naming the first lattice, material or solver property out of range."""
    from ..geometry.ffd import MAX_DEGREE

    for axis in AXES:
        degree, count = getattr(obj, "Degree" + axis), getattr(obj, "Lattice" + axis)
        if not 1 <= degree <= MAX_DEGREE:
            raise ValueError(f"{obj.Label}: Degree{axis} must be 1..{MAX_DEGREE} (it is {degree})")
        if count < degree + 1:
            raise ValueError(f"{obj.Label}: Lattice{axis} must be at least Degree{axis} + 1 = "
                             f"{degree + 1} control points (it is {count})")
    rules = {"Mass": "> 0", "Damping": ">= 0"}
    rules.update({name: ">= 0" for name in TENSIONS + RIGIDITIES})
    rules.update({"Tolerance": ">= 0", "TimeStep": "> 0"})
    require_numbers(obj, rules)
    if obj.Steps < 0:
        raise ValueError(f"{obj.Label}: Steps must be >= 0 (it is {obj.Steps})")


def arguments(obj):
    """The keyword arguments of ``geometry.ffd`` from the properties; the spring
    lists must agree in length (ValueError naming them otherwise)."""
    lengths = {name: len(getattr(obj, name)) for name in ("SpringPoint", "SpringTarget", "SpringStiffness")}
    if len(set(lengths.values())) > 1:
        listed = ", ".join(f"{name} has {n}" for name, n in lengths.items())
        raise ValueError(f"the spring lists must have one entry per spring ({listed})")
    springs = [(tuple(p), tuple(t), k) for p, t, k in zip(obj.SpringPoint, obj.SpringTarget, obj.SpringStiffness)]
    return {"springs": springs,
            "fix": list(obj.HeldFaces) + [tuple(p) for p in obj.HeldPoints],
            "lattice": tuple(getattr(obj, "Lattice" + a) for a in AXES),
            "degree": tuple(getattr(obj, "Degree" + a) for a in AXES),
            "tolerance": float(obj.Tolerance) if float(obj.Tolerance) != 0 else None,
            "steps": obj.Steps, "dt": obj.TimeStep,
            "mass": obj.Mass, "damping": obj.Damping,
            "tension": tuple(getattr(obj, n) for n in TENSIONS),
            "rigidity": tuple(getattr(obj, n) for n in RIGIDITIES)}


def status_text(report):
    if report["affine"]:
        how = "an affine map, applied exactly"
    else:
        how = (f"{report['faces']} face(s) re-approximated, deviation {report['deviation']:.2g} mm "
               f"(tolerance {report['tolerance']:.2g} mm)")
    gaps = report["solver"]["spring_gaps"]
    pulled = f"; largest spring gap {max(g[0] for g in gaps):.3g} -> {max(g[1] for g in gaps):.3g} mm" if gaps else ""
    lo, hi = report["jacobian"][:2]
    return f"{how}{pulled}; volume change x{lo:.3g}..x{hi:.3g}; {report['seconds']:.2f} s"


def makeFFD(base, springs=(), fix=(), lattice=(4, 4, 4), degree=(2, 2, 2), name="FFD", **material):
    """A free-form deformation feature on ``base``'s shape.

    Parameters
    ----------
    base : App.DocumentObject with a Shape.
    springs, fix, lattice, degree, **material : as for ``dn.ffd`` (the initial
        property values; edit them afterwards, e.g. ``obj.SpringTarget``).
    name : name of the new object.

    Returns the new ``Part::FeaturePython``, recomputed once.
    """
    if base is None or not hasattr(base, "Shape"):
        raise ValueError("makeFFD: the base must be a document object with a shape")
    require_solver()
    props = _initial_properties(springs, fix, lattice, degree, material)
    doc = base.Document
    obj = doc.addObject("Part::FeaturePython", name)
    DNurbsFFD(obj)
    obj.Base = base
    for prop, value in props.items():
        setattr(obj, prop, value)
    if FreeCAD.GuiUp:
        from ..gui.ffd_view_provider import ViewProviderDNurbsFFD

        ViewProviderDNurbsFFD(obj.ViewObject)
        base.ViewObject.Visibility = False
    obj.recompute()
    return obj


def _initial_properties(springs, fix, lattice, degree, material):
    """Property values of the make arguments (checked by the feature itself)."""
    V = FreeCAD.Vector
    props = {}
    try:
        springs = [(V(*map(float, p)), V(*map(float, t)), float(k)) for p, t, k in springs]
        fix = [fix] if isinstance(fix, str) else list(fix)
        lattice = (lattice,) * 3 if isinstance(lattice, int) else tuple(lattice)
        degree = (degree,) * 3 if isinstance(degree, int) else tuple(degree)
        props.update({"SpringPoint": [s[0] for s in springs], "SpringTarget": [s[1] for s in springs],
                      "SpringStiffness": [s[2] for s in springs],
                      "HeldFaces": [f for f in fix if isinstance(f, str)],
                      "HeldPoints": [V(*map(float, f)) for f in fix if not isinstance(f, str)]})
        for a, n, p in zip(AXES, lattice, degree):
            props["Lattice" + a], props["Degree" + a] = int(n), int(p)
    except (TypeError, ValueError):
        raise ValueError("makeFFD: springs are (point, target, stiffness), fix names faces or gives "
                         "points, lattice and degree are three integers") from None
    simple = {"mass": "Mass", "damping": "Damping"}
    for key, value in material.items():
        if key in simple:
            props[simple[key]] = float(value)
        elif key in ("tension", "rigidity"):
            names = TENSIONS if key == "tension" else RIGIDITIES
            values = [value] * len(names) if isinstance(value, (int, float)) else list(value)
            if len(values) != len(names):
                raise ValueError(f"makeFFD: {key} takes {len(names)} values (or one)")
            props.update({n: float(v) for n, v in zip(names, values)})
        else:
            raise ValueError(f"makeFFD: unknown option {key!r}; the material is mass, damping, tension, rigidity")
    return props
