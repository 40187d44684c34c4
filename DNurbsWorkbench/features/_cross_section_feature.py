# SPDX-License-Identifier: GPL-3.0-or-later
"""What the sweep and swing features share: their properties, reading the generator
edges and the springs and constraints from them, and the recompute.

Generators are linked as (object, [edge names]); an object linked without edge
names contributes all its edges (a sketch holding one curve). Everything that
shapes the generators is a property: the material (tension α and rigidity β of
eq. 15 per generator), springs on each generator and on the surface (eq. 19),
fixed control points, material points and tangents held where they are drawn.
"""

import FreeCAD

from ._checks import require_number
from ._errors import feature_errors
from ._properties import PropertyTable
from ._solver import require_solver

REST_MODES = ["Drawn", "None"]
GENERATORS = ("Profile", "Trajectory")


def _generator_properties(role, default_tension, default_rigidity):
    lower = role.lower()
    return (
        ("App::PropertyFloat", role + "Tension", "Material",
         "Tension alpha of the %s (eq. 15): resistance to stretching" % lower, default_tension),
        ("App::PropertyFloat", role + "Rigidity", "Material",
         "Rigidity beta of the %s (eq. 15): resistance to bending" % lower, default_rigidity),
        ("App::PropertyIntegerList", role + "Fixed", role,
         "Control points of the %s held where they are (0-based indices)" % lower, []),
        ("App::PropertyFloatList", role + "HeldU", role,
         "Material points of the %s (u in [0, 1]) held where they are drawn" % lower, []),
        ("App::PropertyFloatList", role + "TangentU", role,
         "Material points of the %s (u in [0, 1]) whose tangent keeps its drawn direction"
         % lower, []),
        ("App::PropertyFloatList", role + "SpringU", role,
         "Material point (u in [0, 1]) of each spring on the %s" % lower, []),
        ("App::PropertyVectorList", role + "SpringTarget", role,
         "Where each spring on the %s pulls its point to (mm)" % lower, []),
        ("App::PropertyFloatList", role + "SpringStiffness", role,
         "Stiffness of each spring on the %s (eq. 19), relative to tension and rigidity"
         % lower, []),
    )


COMMON_PROPERTIES = (
    ("App::PropertyLinkSubList", "Profile", "Base",
     "The profile: edges of one object (one curve or a connected chain)", None),
    ("App::PropertyLinkSubList", "Trajectory", "Base",
     "The trajectory: edges of one object (one curve or a connected chain)", None),
    ("App::PropertyBool", "Solid", "Base",
     "Make a closed solid (planar caps where needed); off: the surface only", True),
    ("App::PropertyEnumeration", "Rest", "Material",
     "Drawn: the generators' energy measures the change from the drawn curves (nothing moves "
     "without springs); None: eq. (15) as in the paper (tension shrinks free curves)", "Drawn"),
) + _generator_properties("Profile", 1.0, 0.1) + _generator_properties("Trajectory", 1.0, 0.1) + (
    ("App::PropertyFloatList", "SpringU", "Springs",
     "u (along the profile, in [0, 1]) of each spring on the surface", []),
    ("App::PropertyFloatList", "SpringV", "Springs",
     "v (along the trajectory, in [0, 1]) of each spring on the surface", []),
    ("App::PropertyVectorList", "SpringTarget", "Springs",
     "Where each surface spring pulls its material point to (mm)", []),
    ("App::PropertyFloatList", "SpringStiffness", "Springs",
     "Stiffness of each surface spring (eq. 19); its force reaches the generators "
     "through the chain rule", []),
    ("App::PropertyFloat", "Tolerance", "Solver",
     "Equilibrium reached when a step moves the generators by less than this x their size",
     1e-10),
    ("App::PropertyInteger", "MaxIterations", "Solver", "Most equilibrium iterations", 200),
    ("App::PropertyString", "Status", "Status", "What the last recompute did (read-only)", ""),
)
COMMON_ENUMERATIONS = {"Rest": REST_MODES}


class CrossSectionFeature(PropertyTable):
    """Mixin of the DNurbsSweep and DNurbsSwing proxies (with StateMixin).

    Subclasses set ``properties`` (COMMON_PROPERTIES and their own rows), extend
    ``enumerations`` (COMMON_ENUMERATIONS) and implement
    ``build(obj, profile, trajectory, options)`` -> geometry CrossSectionResult
    (options: springs, solid, rest, tolerance, max_iterations).
    """

    properties = COMMON_PROPERTIES
    enumerations = COMMON_ENUMERATIONS

    def execute(self, obj):
        with feature_errors(obj, status_property="Status"):
            require_solver()
            check_numbers(obj)
            profile, trajectory = (read_generator(obj, role) for role in GENERATORS)
            springs = read_surface_springs(obj)
            options = {"springs": springs, "solid": bool(obj.Solid), "rest": obj.Rest.lower(),
                       "tolerance": obj.Tolerance, "max_iterations": obj.MaxIterations}
            try:
                result = self.build(obj, profile, trajectory, options)
            except ValueError as error:  # GeneratorError, CrossSectionError: bad input
                raise type(error)("%s: %s" % (obj.Label, error)) from None
        obj.Shape = result.shape
        obj.Status = status_text(result)


# --- reading the properties -------------------------------------------------------

def check_numbers(obj):
    for role in GENERATORS:
        for name in (role + "Tension", role + "Rigidity"):
            require_number(obj, name, ">= 0")
        if getattr(obj, role + "Tension") == 0 and getattr(obj, role + "Rigidity") == 0:
            raise ValueError("%s: %sTension and %sRigidity are both 0: the %s would have no "
                             "stiffness" % (obj.Label, role, role, role.lower()))
    require_number(obj, "Tolerance", "> 0")
    if obj.MaxIterations < 1:
        raise ValueError("%s: MaxIterations must be >= 1 (it is %d)" % (obj.Label, obj.MaxIterations))


def linked_edges(obj, role):
    """(edges, description) of the generator linked in property ``role``."""
    links = getattr(obj, role)
    if not links:
        raise ValueError("%s: no %s is set" % (obj.Label, role.lower()))
    edges, names = [], []
    for source, subs in links:
        shape = getattr(source, "Shape", None)
        if shape is None or shape.isNull():
            raise ValueError("%s: the %s %s has no shape" % (obj.Label, role.lower(), source.Label))
        subs = [s for s in subs if s]
        if not subs:
            if not shape.Edges:
                raise ValueError("%s: the %s %s has no edges" % (obj.Label, role.lower(), source.Label))
            edges.extend(shape.Edges)
            names.append(source.Label)
            continue
        for sub in subs:
            edges.append(_edge(obj, role, source, shape, sub))
        names.append("%s.%s" % (source.Label, ",".join(subs)))
    return edges, "%s %s" % (role.lower(), " + ".join(names))


def _edge(obj, role, source, shape, sub):
    if not sub.startswith("Edge"):
        raise ValueError("%s: the %s must be edges; %s.%s is not an edge"
                         % (obj.Label, role.lower(), source.Label, sub))
    try:
        return shape.getElement(sub)
    except Exception:  # FreeCAD raises a bare Part.OCCError or ValueError here
        raise ValueError("%s: %s has no %s (it has %d edges; its topology may have changed "
                         "upstream)" % (obj.Label, source.Label, sub, len(shape.Edges))) from None


def read_generator(obj, role):
    """The Generator of ``role`` ("Profile" or "Trajectory") with its springs and constraints."""
    from .. import solver
    from ..geometry.generators import Generator

    edges, name = linked_edges(obj, role)
    material = solver.Material(tension=getattr(obj, role + "Tension"),
                               rigidity=getattr(obj, role + "Rigidity"))
    try:
        g = Generator(edges, name=name, material=material)
        g.fix(list(getattr(obj, role + "Fixed")))
        for u in getattr(obj, role + "HeldU"):
            g.hold_point(u)
        for u in getattr(obj, role + "TangentU"):
            g.hold_tangent(u)
        for u, target, k in zip(*_spring_lists(obj, role + "Spring")):
            g.add_spring(u, (target.x, target.y, target.z), k)
    except ValueError as error:
        raise type(error)("%s: %s" % (obj.Label, error)) from None
    return g


def _spring_lists(obj, prefix, extra=()):
    names = [prefix + "U"] + list(extra) + [prefix + "Target", prefix + "Stiffness"]
    lists = [list(getattr(obj, n)) for n in names]
    if len({len(x) for x in lists}) > 1:
        counts = ", ".join("%s has %d" % (n, len(x)) for n, x in zip(names, lists))
        raise ValueError("%s: the spring lists must have one entry per spring (%s)" % (obj.Label, counts))
    return lists


def read_surface_springs(obj):
    """[(u, v, (x, y, z), stiffness)] of the surface springs."""
    us, vs, targets, ks = _spring_lists(obj, "Spring", extra=("SpringV",))
    return [(u, v, (t.x, t.y, t.z), k) for u, v, t, k in zip(us, vs, targets, ks)]


def status_text(result):
    s = result.surface
    nu, nv = s.counts
    text = "%d x %d = %d control points (degrees %d, %d)" % (nu, nv, nu * nv, s.degree_u, s.degree_v)
    text += "; %s" % result.shape.ShapeType.lower()
    report = result.report
    if report["iterations"]:
        text += "; equilibrium after %d iteration(s)" % report["iterations"]
    gaps = list(zip(report["surface_gaps_before"], report["surface_gaps_after"]))
    for before, after in [g for per in zip(report["generator_gaps_before"],
                                           report["generator_gaps_after"]) for g in zip(*per)]:
        gaps.append((before, after))
    if gaps:
        before, after = max(g[0] for g in gaps), max(g[1] for g in gaps)
        text += "; largest spring gap %.3g mm -> %.3g mm" % (before, after)
    return text


def set_generator_link(obj, role, source):
    """Set property ``role`` from an object, (object, [edge names]) or (object, "Edge1")."""
    if isinstance(source, (tuple, list)) and len(source) == 2 and hasattr(source[0], "Shape"):
        target, subs = source
        subs = [subs] if isinstance(subs, str) else list(subs)
    elif hasattr(source, "Shape"):
        target, subs = source, []
    else:
        raise ValueError("the %s must be a document object with edges, or (object, [edge names])"
                         % role.lower())
    setattr(obj, role, [(target, subs)] if subs else [(target, "")])
    return target


def make_feature(proxy_class, view_provider, profile, trajectory, name, properties):
    """Create, set up and recompute a sweep or swing feature (see makeSweep/makeSwing)."""
    objects = [p[0] if isinstance(p, (tuple, list)) else p for p in (profile, trajectory)]
    for role, o in zip(GENERATORS, objects):
        if o is None or not hasattr(o, "Shape") or not hasattr(o, "Document"):
            raise ValueError("make%s: the %s must be a document object with edges, or (object, "
                             "[edge names])" % (proxy_class.__name__[6:], role.lower()))
    require_solver()
    doc = objects[0].Document
    obj = doc.addObject("Part::FeaturePython", name)
    proxy_class(obj)
    for role, source in zip(GENERATORS, (profile, trajectory)):
        set_generator_link(obj, role, source)
    for key, value in properties.items():
        if key not in obj.PropertiesList:
            doc.removeObject(obj.Name)
            raise ValueError("make%s: no property %r" % (proxy_class.__name__[6:], key))
        setattr(obj, key, value)
    if FreeCAD.GuiUp:
        view_provider(obj.ViewObject)
        for o in objects:
            if getattr(o, "ViewObject", None) is not None:
                o.ViewObject.Visibility = False
    obj.recompute()
    return obj

