# SPDX-License-Identifier: GPL-3.0-or-later
"""The rounding feature: ``dn.makeRound(base, edge_names, radius, continuity)`` (API.md §3).

A ``Part::FeaturePython`` whose Shape is ``Base``'s solid with the named edges
rounded by curvature-continuous D-NURBS blends (``geometry.round_edges``).  It
recomputes whenever the base changes; when rounding is impossible, execute()
raises with a message naming the edge and the reason, FreeCAD keeps the last
good shape, and ``Status`` says what went wrong.
"""

import time

import FreeCAD

from ._errors import feature_errors
from ._properties import PropertyTable
from ._solver import require_solver
from ._state import StateMixin

CONTINUITIES = ["G2", "G1"]
METHODS = ["D-NURBS", "Closed form"]

# (type, name, group, tooltip, default) of every property
PROPERTIES = (
    ("App::PropertyLink", "Base", "Base", "The solid whose edges are rounded", None),
    ("App::PropertyStringList", "Edges", "Base",
     "Names of the edges of Base to round (Edge1, Edge5, ...); tangent chains follow", []),
    ("App::PropertyLength", "Radius", "Round",
     "Radius of the rolling ball whose contact curves bound each blend (as Part Fillet)", 1.0),
    ("App::PropertyEnumeration", "Continuity", "Round",
     "G2: the blend matches the faces' curvature along both contact curves; "
     "G1: tangent planes only", "G2"),
    ("App::PropertyFloatConstraint", "Fullness", "Shape",
     "Tangent length of the blend at the contact curves, relative to the ball's arc "
     "(larger is fuller)", (1.0, 0.1, 3.0, 0.05)),
    ("App::PropertyFloat", "Tension", "Shape",
     "Membrane stiffness relative to bending in the blend's energy (0: a thin plate; "
     "larger pulls the blend flatter)", 0.0),
    ("App::PropertyLength", "Setback", "Shape",
     "Where three rounded edges meet at a corner of three planar faces, each blend stops "
     "this much further back from the vertex and two patches fill the six-sided corner "
     "(0: one corner patch between the blends' sections through the corner ball)", 0.0),
    ("App::PropertyEnumeration", "Method", "Solver",
     "D-NURBS: relax the blend to minimal energy under the continuity constraints; "
     "Closed form: the relaxation's fully determined starting sections", "D-NURBS"),
    ("App::PropertyIntegerConstraint", "PolesAcross", "Solver",
     "Control points across each blend (6 hold the continuity conditions; the rest "
     "are shaped by the energy)", (8, 6, 24, 1)),
    ("App::PropertyString", "Status", "Status", "What the last recompute did (read-only)", ""),
)


class DNurbsRound(PropertyTable, StateMixin):
    """Proxy of the rounding feature; the work is in ``geometry.round_edges``."""

    properties = PROPERTIES
    enumerations = {"Continuity": CONTINUITIES, "Method": METHODS}

    def execute(self, obj):
        from ..geometry import round_edges
        with feature_errors(obj, status_property="Status"):
            base = check_base(obj)
            method = "dnurbs" if obj.Method == "D-NURBS" else "closed_form"
            if method == "dnurbs":
                require_solver()
            report = {}
            start = time.perf_counter()
            try:
                solid = round_edges(base.Shape, list(obj.Edges), float(obj.Radius),
                                    obj.Continuity, fullness=float(obj.Fullness),
                                    tension=float(obj.Tension), setback=float(obj.Setback),
                                    report=report, method=method,
                                    poles_across=int(obj.PolesAcross))
            except ValueError as error:
                # The geometry layer names the edge or vertex; say which feature too.
                raise ValueError("%s: %s" % (obj.Label, error)) from None
            elapsed = time.perf_counter() - start
        obj.Shape = solid
        obj.Status = status_text(obj, report, elapsed)


def check_base(obj):
    """The Base object, or ValueError saying what is missing."""
    label = obj.Label
    base = obj.Base
    if base is None:
        raise ValueError("%s: no Base solid is set" % label)
    shape = getattr(base, "Shape", None)
    if shape is None or shape.isNull():
        raise ValueError("%s: %s has no shape" % (label, base.Label))
    if len(shape.Solids) != 1:
        raise ValueError("%s: %s must be one solid (it has %d)" % (label, base.Label,
                                                                   len(shape.Solids)))
    if not obj.Edges:
        raise ValueError("%s: no edges of %s are selected" % (label, base.Label))
    missing = [n for n in obj.Edges if not n.startswith("Edge") or not n[4:].isdigit() or
               int(n[4:]) > len(shape.Edges) or int(n[4:]) < 1]
    if missing:
        raise ValueError("%s: %s has no %s (it has %d edges; its topology may have changed "
                         "upstream)" % (label, base.Label, ", ".join(missing), len(shape.Edges)))
    return base


def status_text(obj, report, elapsed):
    seams = report.get("seams") or {}
    text = "%d edge(s), %s, %.2f s" % (len(obj.Edges), obj.Continuity, elapsed)
    if report.get("corners"):
        text += ", %d corner patch(es)" % report["corners"]
    if seams:
        text += "; worst seam: gap %.1e mm, angle %.1e deg" % (seams["gap"], seams["angle"])
        if obj.Continuity == "G2":
            text += ", r*dk %.1e" % seams["r_dk"]
    return text


def makeRound(base, edge_names, radius, continuity="G2", name="Round"):
    """A rounding feature on ``base``'s solid.

    Parameters
    ----------
    base : App.DocumentObject with a solid Shape.
    edge_names : list of str, sub-element names of ``base`` ("Edge1", "Edge5", ...).
    radius : float, mm (the rolling ball's radius, as for Part Fillet).
    continuity : "G2" (default) or "G1".
    name : name of the new object.

    Returns the new ``Part::FeaturePython``, recomputed once.  It recomputes when
    ``base`` changes.
    """
    if base is None or not hasattr(base, "Shape"):
        raise ValueError("makeRound: the base must be a document object with a solid shape")
    if isinstance(edge_names, str):
        edge_names = [edge_names]
    edge_names = list(edge_names)
    if not edge_names or not all(isinstance(n, str) for n in edge_names):
        raise ValueError("makeRound: edge_names must be a list of names such as 'Edge5'")
    if continuity not in CONTINUITIES:
        raise ValueError("makeRound: continuity must be 'G1' or 'G2', got %r" % (continuity,))
    try:
        radius = float(radius)
    except (TypeError, ValueError):
        raise ValueError("makeRound: radius must be a number of millimetres") from None
    if not radius > 0:
        raise ValueError("makeRound: radius must be positive, got %g mm" % radius)
    require_solver()
    doc = base.Document
    obj = doc.addObject("Part::FeaturePython", name)
    DNurbsRound(obj)
    obj.Base = base
    obj.Edges = edge_names
    obj.Radius = radius
    obj.Continuity = continuity
    if FreeCAD.GuiUp:
        from ..gui.round_view_provider import ViewProviderDNurbsRound
        ViewProviderDNurbsRound(obj.ViewObject)
        base.ViewObject.Visibility = False
    obj.recompute()
    return obj
