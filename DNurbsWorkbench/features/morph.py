# SPDX-License-Identifier: GPL-3.0-or-later
"""The shape metamorphosis feature: ``dn.makeMorph(obj_a, obj_b)`` (shared/API.md §3).

A ``Part::FeaturePython`` whose Shape is the D-NURBS blending surface between two (or
more) closed planar profiles (``geometry/morph.py``), or, with Output = "Section", the
intermediate profile at the blend parameter T. Setting T switches the output to the
section; the GUI's animation command steps T. Every recompute rebuilds the morph from the
linked profiles (~30 ms for the paper's examples).
"""

import FreeCAD

from ..geometry._morph_errors import MorphError
from ..geometry.morph import morph
from ._checks import require_numbers
from ._errors import feature_errors
from ._properties import PropertyTable
from ._solver import require_solver
from ._state import StateMixin

OUTPUTS = ["Surface", "Section"]
ROTATION_CONSTRAINTS = ["Arc", "Radial"]
PARAMETRIZATIONS = ["Edges", "Length"]
ENUMERATIONS = {"Output": OUTPUTS, "RotationConstraint": ROTATION_CONSTRAINTS,
                "Parametrization": PARAMETRIZATIONS}

# (type, name, group, tooltip, default) of every property, in the property editor's order.
PROPERTIES = (
    ("App::PropertyLinkSub", "ShapeA", "Base",
     "The first closed planar profile: a sketch, wire, edge or face (or one edge or face of "
     "an object)", None),
    ("App::PropertyLinkSub", "ShapeB", "Base", "The last closed planar profile", None),
    ("App::PropertyLinkList", "Intermediate", "Base",
     "Profiles the blend passes through between ShapeA and ShapeB, in order", None),
    ("App::PropertyFloat", "TensionU", "Energy",
     "Tension alpha11 across the shapes (eq. 15); 1000 alone gives the linear blend", 1000.0),
    ("App::PropertyFloat", "TensionV", "Energy", "Tension alpha22 around the shapes", 0.0),
    ("App::PropertyFloat", "RigidityUU", "Energy",
     "Rigidity beta11 across the shapes (eq. 15); the paper's helical preset uses 1000", 0.0),
    ("App::PropertyFloat", "RigidityUV", "Energy", "Twist rigidity beta12", 0.0),
    ("App::PropertyFloat", "RigidityVV", "Energy", "Rigidity beta22 around the shapes", 0.0),
    ("App::PropertyBool", "PreserveRotation", "Rotation",
     "Helical blend: the sections turn by the rotation between the shapes instead of "
     "shrinking (paper Fig. 7c)", False),
    ("App::PropertyEnumeration", "RotationConstraint", "Rotation",
     "Arc: the helical rows are held on the rotated blend (rotated copies turn rigidly); "
     "Radial: only their distance from the axis is held, the energy does the rest", "Arc"),
    ("App::PropertyBool", "EstimateRotation", "Rotation",
     "Estimate the rotation from the correspondence (least squares); off: use Rotation", True),
    ("App::PropertyAngle", "Rotation", "Rotation",
     "Rotation from each shape to the next, counter-clockwise (when EstimateRotation is off)",
     0.0),
    ("App::PropertyAngle", "EstimatedRotation", "Rotation",
     "The least-squares rotation from ShapeA to the next shape (read-only)", 0.0),
    ("App::PropertyFloat", "Offset", "Correspondence",
     "Cyclic shift of the later shapes' parametrization, as a fraction of a turn (0..1)", 0.0),
    ("App::PropertyEnumeration", "Parametrization", "Correspondence",
     "Edges: edge k of one wire corresponds to edge k of the other; Length: by arc length "
     "share", "Edges"),
    ("App::PropertyLength", "Height", "Surface",
     "How far the surface is lifted along the normal when the shapes share one plane "
     "(0: their size)", 0.0),
    ("App::PropertyInteger", "Rows", "Surface",
     "Control rows across the shapes of the free blend (0: 2 x shapes - 1, the paper's 3)", 0),
    ("App::PropertyEnumeration", "Output", "Output",
     "Surface: the blending surface; Section: the intermediate shape at T", "Surface"),
    ("App::PropertyFloatConstraint", "T", "Output",
     "Blend parameter 0..1 of the section; setting it shows the section", (0.5, 0.0, 1.0, 0.05)),
    ("App::PropertyString", "Status", "Status", "What the last recompute did (read-only)", ""),
)


class DNurbsMorph(PropertyTable, StateMixin):
    """Proxy of the morph feature; the work is in ``geometry/morph.py``."""

    properties = PROPERTIES
    enumerations = ENUMERATIONS
    read_only = ("EstimatedRotation", "Status")

    def onChanged(self, obj, prop):
        # Setting T asks for the section; not while the object is built or read from a file.
        if (prop == "T" and "Status" in obj.PropertiesList and "Restore" not in obj.State
                and obj.Output != "Section"):
            obj.Output = "Section"

    def execute(self, obj):
        with feature_errors(obj, status_property="Status"):
            require_solver()
            shapes = linked_profiles(obj)
            try:
                result = morph(*shapes, names=profile_names(obj), **morph_options(obj))
            except MorphError as error:
                raise MorphError(f"{obj.Label}: {error}") from None
            shape = (result.section(obj.T) if obj.Output == "Section"
                     else result.surface.toShape())
        obj.Shape = shape
        obj.EstimatedRotation = result.report["estimated_angles"][0]
        obj.Status = status_text(result, obj)


# --- reading the properties -----------------------------------------------------------

def linked_profiles(obj):
    """[Part.Shape] of ShapeA, the Intermediate objects and ShapeB; ValueError names a gap."""
    shapes = [_linked(obj, "ShapeA")]
    for k, other in enumerate(obj.Intermediate):
        shape = getattr(other, "Shape", None)
        if shape is None or shape.isNull():
            raise ValueError(f"{obj.Label}: Intermediate {k + 1} ({other.Label}) has no shape")
        shapes.append(shape)
    shapes.append(_linked(obj, "ShapeB"))
    return shapes


def profile_names(obj):
    """How messages call the inputs: "Sketch (ShapeA)", "Ellipse (Intermediate 1)", ..."""
    def named(link, role):
        source, subs = link
        sub = f".{subs[0]}" if subs and subs[0] else ""
        return f"{source.Label}{sub} ({role})"

    return ([named(obj.ShapeA, "ShapeA")]
            + [f"{o.Label} (Intermediate {k + 1})" for k, o in enumerate(obj.Intermediate)]
            + [named(obj.ShapeB, "ShapeB")])


def _linked(obj, name):
    link = getattr(obj, name)
    if link is None:
        raise ValueError(f"{obj.Label}: {name} is not set (link a closed planar profile)")
    source, subs = link
    shape = getattr(source, "Shape", None)
    if shape is None or shape.isNull():
        raise ValueError(f"{obj.Label}: {name} ({source.Label}) has no shape")
    if not subs or not subs[0]:
        return shape
    try:
        return shape.getElement(subs[0])
    except Exception:  # FreeCAD raises a bare Part.OCCError or ValueError here
        raise ValueError(f"{obj.Label}: {name}: {source.Label} has no {subs[0]} (it has "
                         f"{len(shape.Faces)} faces and {len(shape.Edges)} edges; its "
                         "topology may have changed upstream)") from None


def morph_options(obj):
    """Keyword arguments of ``geometry.morph.morph`` from the properties (checked)."""
    require_numbers(obj, {"Offset": "in [0, 1)"})
    if obj.Rows < 0:
        raise ValueError(f"{obj.Label}: Rows must be 0 (automatic) or at least 3 "
                         f"(it is {obj.Rows})")
    require_numbers(obj, {name: ">= 0" for name in ("TensionU", "TensionV", "RigidityUU",
                                                    "RigidityUV", "RigidityVV", "Height")})
    require_numbers(obj, {"Rotation": "finite"})
    height = float(obj.Height)
    options = {"tension": (obj.TensionU, obj.TensionV),
               "rigidity": (obj.RigidityUU, obj.RigidityUV, obj.RigidityVV),
               "preserve_rotation": obj.PreserveRotation,
               "rotation_constraint": obj.RotationConstraint.lower(),
               "offset": obj.Offset, "parametrization": obj.Parametrization.lower(),
               "height": height if height > 0 else None,
               "rows": obj.Rows if obj.Rows > 0 else None}
    if not obj.EstimateRotation:
        options["rotation"] = float(obj.Rotation)
    return options


def status_text(result, obj):
    r = result.report
    kind = "helical" if obj.PreserveRotation else "free"
    nu, nv = result.surface.NbUPoles, result.surface.NbVPoles
    shapes = len(result.times)
    if r["compatibility"] == "exact":
        compat = "shapes made compatible exactly"
    else:
        compat = f"shapes re-approximated (deviation {max(r['deviations']):.3g} mm)"
    turned = ", ".join(f"{a:.4g}" for a in result.angles)
    flipped = [k + 1 for k, f in enumerate(r["reversed"]) if f]
    notes = f"; shape(s) {flipped} reversed to run like ShapeA" if flipped else ""
    output = f"section at T = {obj.T:g}" if obj.Output == "Section" else "surface"
    return (f"{kind} blend of {shapes} shapes, {nu} x {nv} control net; {compat}; rotation "
            f"{turned} deg{notes}; output: {output}")


# --- the make function ---------------------------------------------------------------

def _link_value(item, what):
    if isinstance(item, tuple) and len(item) == 2:
        source, sub = item
        return (source, [sub] if isinstance(sub, str) else list(sub))
    if not hasattr(item, "Shape"):
        raise ValueError(f"makeMorph: {what} must be a document object with a shape (or "
                         f"(object, 'Edge1')), got {item!r}")
    return (item, [])


def makeMorph(obj_a, obj_b, intermediate=(), name="Morph", **properties):
    """A morph feature blending the profile of ``obj_a`` into that of ``obj_b``.

    Parameters
    ----------
    obj_a, obj_b : App.DocumentObject or (App.DocumentObject, "Edge1"/"Face2")
        Closed planar profiles (sketches, wires, closed edges, faces).
    intermediate : sequence of App.DocumentObject
        Profiles the blend passes through, in order.
    name : str
        Name of the new object.
    **properties
        Initial property values, e.g. ``PreserveRotation=True, RigidityUU=1000, TensionU=0``.

    Returns the new ``Part::FeaturePython``, recomputed once (see docs/morphing.md).
    """
    link_a, link_b = _link_value(obj_a, "obj_a"), _link_value(obj_b, "obj_b")
    for item in intermediate:
        _link_value(item, "intermediate")
    known = {p[1] for p in PROPERTIES}
    for key in properties:
        if key not in known:
            raise ValueError(f"makeMorph: {key!r} is not a property of a morph")
    require_solver()
    doc = link_a[0].Document
    obj = doc.addObject("Part::FeaturePython", name)
    DNurbsMorph(obj)
    obj.ShapeA, obj.ShapeB = link_a, link_b
    obj.Intermediate = list(intermediate)
    for key, value in properties.items():
        setattr(obj, key, value)
    if FreeCAD.GuiUp:
        from ..gui.morph_view_provider import ViewProviderDNurbsMorph

        ViewProviderDNurbsMorph(obj.ViewObject)
        for source in [link_a[0], link_b[0]] + list(intermediate):
            source.ViewObject.Visibility = False
    obj.recompute()
    return obj

