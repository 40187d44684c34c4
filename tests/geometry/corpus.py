# SPDX-License-Identifier: GPL-3.0-or-later
"""Shapes to round, shared by the rounding tests and bench/round_vs_occt.py.

Each case builds a fresh solid and picks its edges by geometry (edge names are
what a user would pass), so the cases do not depend on OpenCASCADE's numbering.
"""

from dataclasses import dataclass, field
import math

import FreeCAD
import Part

from DNurbsWorkbench.geometry.continuity import new_faces  # noqa: F401  (re-exported)

V = FreeCAD.Vector


@dataclass
class Case:
    """A solid, the names of the edges to round, the radius (mm) and what it covers."""
    name: str
    shape: object
    edges: list
    radius: float
    kind: str
    options: dict = field(default_factory=dict)     # more round_edges arguments (setback)


def edges_where(shape, predicate, what):
    """Names ("EdgeN") of the edges of ``shape`` for which ``predicate(edge)`` holds."""
    out = ["Edge%d" % (i + 1) for i, e in enumerate(shape.Edges) if predicate(e)]
    if not out:
        raise LookupError("no edge %s" % what)
    return out


def edges_near(shape, point, tol=1e-6):
    """Names of the edges whose centre of mass is at ``point``."""
    return edges_where(shape, lambda e: (e.CenterOfMass - point).Length < tol, "at %s" % point)


def circle_edges(shape, z, radius):
    """Names of closed circular edges at height ``z`` with ``radius``."""
    def is_circle(e):
        return (not e.Degenerated and e.isClosed() and hasattr(e.Curve, "Radius") and
                abs(e.Curve.Radius - radius) < 1e-6 and abs(e.CenterOfMass.z - z) < 1e-6)
    return edges_where(shape, is_circle, "circle r=%g at z=%g" % (radius, z))


def prism(points, height):
    """Extrude the closed polygon ``points`` ((x, y) pairs) by ``height`` along z."""
    wire = Part.makePolygon([V(x, y, 0) for x, y in points] + [V(*points[0], 0)])
    return Part.Face(wire).extrude(V(0, 0, height))


def wedge(angle_deg, convex=True, length=20.0, arm=15.0):
    """A prism whose vertical edge through the origin has dihedral ``angle_deg``.

    convex: a triangular prism, interior angle ``angle_deg`` at the origin.
    Otherwise a block with a notch of opening ``angle_deg`` at the origin: the
    edge there is concave.
    """
    a = math.radians(angle_deg)
    tip = (arm * math.cos(a), arm * math.sin(a))
    if convex:
        pts = [(0.0, 0.0), (arm, 0.0), tip]
    else:
        pts = [(0.0, 0.0), (arm, 0.0), (arm, -arm), (-arm, -arm), (-arm, tip[1]), tip]
    shape = prism(pts, length)
    return shape, edges_near(shape, V(0, 0, length / 2))


def cases():
    """The rounding corpus: list of Case."""
    out = []
    box = Part.makeBox(20, 20, 20)
    out.append(Case("box_edge", box, edges_near(box, V(10, 0, 20)), 3.0, "plane/plane convex 90"))
    out.append(Case("box_two_edges", box, edges_near(box, V(10, 0, 20)) +
                    edges_near(box, V(10, 20, 0)), 3.0, "two separate edges"))
    cyl = Part.makeCylinder(10, 20)
    out.append(Case("cylinder_rim", cyl, circle_edges(cyl, 20, 10), 2.0,
                    "plane/cylinder convex closed"))
    plate = Part.makeBox(40, 40, 5, V(-20, -20, -5))
    boss = plate.fuse(Part.makeCylinder(6, 10)).removeSplitter()
    out.append(Case("boss_on_plate", boss, circle_edges(boss, 0, 6), 2.0,
                    "plane/cylinder concave closed"))
    block = Part.makeBox(40, 40, 20, V(-20, -20, -20))
    pocket = block.cut(Part.makeCylinder(8, 10, V(0, 0, -10))).removeSplitter()
    out.append(Case("pocket_floor", pocket, circle_edges(pocket, -10, 8), 2.0,
                    "plane/cylinder concave closed (pocket floor)"))
    out.append(Case("pocket_rim", pocket, circle_edges(pocket, 0, 8), 2.0,
                    "plane/cylinder convex closed (hole rim)"))
    lshape = l_shape()
    out.append(Case("l_inner", lshape, edges_near(lshape, V(10, 0, 4)), 3.0,
                    "plane/plane concave 90"))
    for angle in (30, 60, 120, 150):
        shape, edges = wedge(angle)
        out.append(Case("wedge_%d" % angle, shape, edges, 2.0,
                        "plane/plane convex %d" % angle))
    for angle in (30, 60, 120, 150):
        shape, edges = wedge(angle, convex=False)
        out.append(Case("notch_%d" % angle, shape, edges, 2.0,
                        "plane/plane concave %d" % angle))
    cone = Part.makeCone(10, 4, 10)
    out.append(Case("cone_base", cone, circle_edges(cone, 0, 10), 1.5,
                    "plane/cone convex closed"))
    slot = Part.makeBox(20, 10, 8).fuse([Part.makeCylinder(5, 8, V(0, 5, 0)),
                                         Part.makeCylinder(5, 8, V(20, 5, 0))]).removeSplitter()
    top = edges_where(slot, lambda e: abs(e.BoundBox.ZMin - 8) < 1e-9 and
                      abs(e.BoundBox.ZMax - 8) < 1e-9, "on top of the slot")
    out.append(Case("slot_rim", slot, top[:1], 1.5,
                    "tangent chain, closed: lines and arcs, plane/plane and plane/cylinder"))
    block = Part.makeBox(20, 20, 10)
    corner = [e for e in block.Edges if (e.CenterOfMass - V(20, 20, 5)).Length < 1e-9]
    rounded = block.makeFillet(6.0, corner)
    arc = edges_where(rounded, lambda e: hasattr(e.Curve, "Radius") and
                      abs(e.CenterOfMass.z - 10) < 1e-9, "arc on top")
    out.append(Case("corner_chain", rounded, arc, 2.0,
                    "tangent chain, open: line, arc, line on a filleted block"))
    extruded = bspline_top_prism()
    out.append(Case("extrusion_top", extruded, edges_where(
        extruded, lambda e: abs(e.BoundBox.YMin) < 1e-9 and abs(e.BoundBox.YMax) < 1e-9 and
        e.BoundBox.ZMax > 8.5, "free-form front top"), 1.5,
        "surface of extrusion / plane, free-form edge"))
    loft = bspline_loft()
    out.append(Case("bspline_face", loft, edges_where(
        loft, lambda e: abs(e.BoundBox.YMin) < 1e-9 and abs(e.BoundBox.YMax) < 1e-9 and
        e.BoundBox.ZMax > 8.5, "free-form front top"), 1.5,
        "BSpline surface / plane, free-form edge"))
    vase = revolved_vase()
    out.append(Case("revolution_rim", vase, circle_edges(vase, 12.0, vase_top_radius()), 1.0,
                    "plane / surface of revolution, closed"))
    bracket = build_round_bracket()
    out.append(Case("bracket", bracket, bracket_edges(bracket), 2.5,
                    "five separate edges: concave/convex lines and circles"))
    pocketed = rectangular_pocket()
    out.append(Case("square_pocket_floor", pocketed, edges_near(pocketed, V(20, 12, 10)), 2.0,
                    "plane/plane concave, ending on the pocket's walls"))
    out.append(Case("square_pocket_corner", pocketed, edges_near(pocketed, V(10, 12, 15)), 2.0,
                    "plane/plane concave vertical corner of a pocket"))
    donut = Part.makeBox(40, 40, 4, V(-20, -20, -4)).fuse(Part.makeTorus(10, 3)).removeSplitter()
    out.append(Case("torus_on_plate", donut, circle_edges(donut, 0, 13), 1.0,
                    "plane / torus concave closed"))
    nurbs_box = Part.makeBox(20, 20, 20).toNurbs().Solids[0]
    out.append(Case("nurbs_box", nurbs_box, edges_near(nurbs_box, V(10, 0, 20)), 3.0,
                    "every face a B-spline surface, end faces too"))
    notched = Part.makeBox(20, 20, 10).cut(Part.makeCylinder(6, 10, V(20, 0, 0)))
    out.append(Case("cylinder_end", notched, edges_where(
        notched, lambda e: abs(e.BoundBox.YMin) < 1e-9 and abs(e.BoundBox.YMax) < 1e-9 and
        abs(e.BoundBox.ZMin - 10) < 1e-9 and e.Length > 10, "front top"), 2.0,
        "edge ending on a cylindrical end face"))
    spline_prism = bspline_top_prism().toNurbs().Solids[0]
    out.append(Case("bspline_prism", spline_prism, edges_where(
        spline_prism, lambda e: abs(e.BoundBox.YMin) < 1e-9 and abs(e.BoundBox.YMax) < 1e-9
        and e.BoundBox.ZMax > 8.5, "free-form front top"), 1.5,
        "B-spline / B-spline free-form edge, B-spline end faces"))
    dome = Part.makeBox(30, 30, 4, V(-15, -15, -4)).fuse(
        Part.makeSphere(8, V(0, 0, -3))).removeSplitter()
    ring = math.sqrt(8 ** 2 - 3 ** 2)
    out.append(Case("sphere_on_plate", dome, circle_edges(dome, 0.0, ring), 1.5,
                    "plane / sphere concave closed"))
    return out


def rectangular_pocket():
    """A 40 x 40 x 20 block with a 20 x 16 x 10 pocket in its top."""
    return Part.makeBox(40, 40, 20).cut(Part.makeBox(20, 16, 10, V(10, 12, 10)))


def build_round_bracket():
    """The rounding sample part (resources/samples/round_bracket.brep): an L bracket
    60 x 40 mm with a 6 mm plate and wall, a boss (r 7, 8 high) on the plate and a
    hole (r 5) through the wall."""
    plate = Part.makeBox(60, 40, 6)
    wall = Part.makeBox(6, 40, 40)
    boss = Part.makeCylinder(7, 8, V(38, 20, 6))
    hole = Part.makeCylinder(5, 6, V(0, 20, 26), V(1, 0, 0))
    return plate.fuse([wall, boss]).removeSplitter().cut(hole).removeSplitter()


def bracket_edges(shape):
    """The bracket's edges to round: the inner (concave) and outer (convex) corner of
    the L, the boss's base (concave) and top rim (convex), the hole's inner rim."""
    hole_rim = edges_where(shape, lambda e: not e.Degenerated and e.isClosed() and
                           hasattr(e.Curve, "Radius") and abs(e.Curve.Radius - 5) < 1e-9 and
                           abs(e.CenterOfMass.x - 6) < 1e-9, "hole rim")
    return (edges_near(shape, V(6, 20, 6)) + edges_near(shape, V(0, 20, 0)) +
            circle_edges(shape, 6, 7) + circle_edges(shape, 14, 7) + hole_rim)


def _top_profile(height_mid):
    """Closed XZ profile: a 20 mm base, straight sides, a free-form (BSpline) top."""
    top = Part.BSplineCurve()
    top.interpolate([V(20, 0, 8), V(14, 0, height_mid), V(7, 0, 9.5), V(0, 0, 7.5)])
    edges = [Part.makeLine(V(0, 0, 0), V(20, 0, 0)), Part.makeLine(V(20, 0, 0), V(20, 0, 8)),
             top.toShape(), Part.makeLine(V(0, 0, 7.5), V(0, 0, 0))]
    return Part.Wire(edges)


def bspline_top_prism():
    """The profile extruded along y: its top is a surface of extrusion."""
    return Part.Face(_top_profile(11.0)).extrude(V(0, 15, 0))


def bspline_loft():
    """A loft between two different profiles: its top is a BSpline surface."""
    back = _top_profile(9.0)
    back.translate(V(0, 15, 0))
    return Part.makeLoft([_top_profile(11.0), back], True, False)


def vase_top_radius():
    return 7.0


def revolved_vase():
    """A solid of revolution: free-form side (BSpline meridian), flat top and bottom."""
    side = Part.BSplineCurve()
    side.interpolate([V(9, 0, 0), V(11, 0, 4), V(8, 0, 9), V(vase_top_radius(), 0, 12)])
    profile = Part.Wire([Part.makeLine(V(0, 0, 0), V(9, 0, 0)), side.toShape(),
                         Part.makeLine(V(vase_top_radius(), 0, 12), V(0, 0, 12)),
                         Part.makeLine(V(0, 0, 12), V(0, 0, 0))])
    return Part.Face(profile).revolve(V(0, 0, 0), V(0, 0, 1), 360)


def at_vertex(shape, point):
    """Names of the edges of ``shape`` that end at ``point``."""
    return edges_where(shape, lambda e: any((v.Point - point).Length < 1e-9 for v in e.Vertexes),
                       "at %s" % point)


def flush_rib():
    """A 40 x 40 x 5 plate with a 10 x 8 x 10 rib standing flush with its front face."""
    return Part.makeBox(40, 40, 5, V(0, 0, -5)).fuse(
        Part.makeBox(10, 8, 10, V(15, 0, 0))).removeSplitter()


def flush_rib_edges(shape):
    """The rib's base (concave, three edges), the plate's front top edges beside it and
    the rib's four vertical edges (convex)."""
    def box_edge(e, x0, x1, y0, y1, z0, z1):
        b = e.BoundBox
        return (x0 - 1e-9 <= b.XMin and b.XMax <= x1 + 1e-9 and y0 - 1e-9 <= b.YMin and
                b.YMax <= y1 + 1e-9 and z0 - 1e-9 <= b.ZMin and b.ZMax <= z1 + 1e-9)
    base = edges_where(shape, lambda e: box_edge(e, 15, 25, 0, 8, 0, 0) and e.BoundBox.YMax > 1e-9,
                       "rib base")
    front = edges_where(shape, lambda e: box_edge(e, 0, 40, 0, 0, 0, 0), "plate front")
    vertical = edges_where(shape, lambda e: box_edge(e, 15, 25, 0, 8, 0, 10) and
                           e.BoundBox.ZMax - e.BoundBox.ZMin > 9.99, "rib verticals")
    return base + front + vertical


def vertex_cases():
    """Selected edges that meet at vertices (issue 6): corners, miters, mixed vertices."""
    out = []
    box = Part.makeBox(20, 20, 20)
    out.append(Case("cube_corner", box, at_vertex(box, V(20, 20, 20)), 3.0,
                    "three convex edges at a box corner: corner patch"))
    out.append(Case("box_all_edges", box, ["Edge%d" % (i + 1) for i in range(12)], 3.0,
                    "all 12 edges of a box: 8 corner patches"))
    out.append(Case("cube_corner_setback", box, at_vertex(box, V(20, 20, 20)), 3.0,
                    "three convex edges at a box corner, set back 1.5 mm: two patches fill "
                    "the six-sided corner", {"setback": 1.5}))
    out.append(Case("box_top_edges", box, edges_where(
        box, lambda e: abs(e.BoundBox.ZMin - 20) < 1e-9 and abs(e.BoundBox.ZMax - 20) < 1e-9,
        "top"), 3.0, "the 4 top edges of a box: mitred corners, vertical edges stay sharp"))
    pocket = rectangular_pocket()
    out.append(Case("pocket_floor_edges", pocket, edges_where(
        pocket, lambda e: abs(e.BoundBox.ZMin - 10) < 1e-9 and abs(e.BoundBox.ZMax - 10) < 1e-9,
        "pocket floor"), 2.0, "the 4 floor edges of a pocket: concave mitred corners"))
    out.append(Case("pocket_all_edges", pocket, edges_where(
        pocket, lambda e: e.BoundBox.XMin > 9.9 and e.BoundBox.XMax < 30.1 and
        e.BoundBox.YMin > 11.9 and e.BoundBox.YMax < 28.1 and e.BoundBox.ZMin > 9.9 and
        e.BoundBox.ZMin < 19.9, "pocket floor and corners"), 2.0,
        "a pocket's floor and corner edges: 4 concave corner patches"))
    quarter = Part.makeCylinder(20, 10, V(0, 0, 0), V(0, 0, 1), 90)
    out.append(Case("quarter_cylinder_corner", quarter, at_vertex(quarter, V(20, 0, 10)), 2.0,
                    "corner patch on a plane, a plane and a cylinder"))
    out.append(Case("quarter_cylinder_axis", quarter, at_vertex(quarter, V(0, 0, 10)), 1.0,
                    "corner patch at the axis; the edges' far ends run into the curved rim"))
    bracket = build_round_bracket()
    inner = edges_near(bracket, V(6, 20, 6))
    out.append(Case("l_bracket_corner", bracket, inner + edges_near(bracket, V(33, 0, 6)) +
                    edges_near(bracket, V(6, 0, 23)), 2.5,
                    "an L's concave inner edge and the convex edges around its end: two passes"))
    rib = flush_rib()
    out.append(Case("rib_on_plate_edge", rib, flush_rib_edges(rib), 1.5,
                    "a rib's base meeting the plate's front edge: three passes"))
    out.append(Case("l_bracket_outer_front", bracket, edges_near(bracket, V(33, 0, 6)) +
                    edges_near(bracket, V(6, 0, 23)), 2.5,
                    "an L's two convex front edges, its concave inner edge sharp: a miter "
                    "past the vertex"))
    block = block_on_plate()
    out.append(Case("block_base_edges", block, edges_where(
        block, lambda e: abs(e.BoundBox.ZMin) < 1e-9 and abs(e.BoundBox.ZMax) < 1e-9 and
        e.BoundBox.XMin > 14.9 and e.BoundBox.XMax < 25.1 and e.BoundBox.YMin > 15.9 and
        e.BoundBox.YMax < 24.1, "block base"), 1.5,
        "the 4 concave base edges of a block, its convex vertical edges sharp: 4 miters "
        "past the vertices"))
    bossed = Part.makeBox(30, 30, 10).fuse(Part.makeCylinder(5, 6, V(15, 15, 10))).removeSplitter()
    out.append(Case("box_boss_all_edges", bossed, every_edge(bossed), 1.0,
                    "every edge of a box with a round boss on top: 8 corner patches, the "
                    "boss's base (concave) and rim (convex) closed"))
    lshape = l_shape()
    out.append(Case("l_side_corners", lshape, [edges_near(lshape, p)[0] for p in (
        V(10, 0, 4), V(0, 10, 4), V(0, 0, 12), V(0, -5, 20), V(10, 0, 20), V(10, 20, 4),
        V(0, 20, 2))], 1.5,
        "an L's inner edge, the side edges running over its blend (one tangent chain in the "
        "second pass) and corner patches at both ends of that chain"))
    out.append(Case("bracket_all_edges", bracket, every_edge(bracket), 1.0,
                    "every edge of the sample bracket (an L with a boss and a hole): "
                    "corners, miters, passes, closed rims"))
    out.append(Case("l_all_edges", lshape, every_edge(lshape), 1.5,
                    "all 18 edges of an L: corners, the inner edge first, both side chains "
                    "over its blend with corners at their ends"))
    out.append(Case("block_all_edges", block, edges_where(
        block, lambda e: e.BoundBox.XMin > 14.9 and e.BoundBox.XMax < 25.1 and
        e.BoundBox.YMin > 15.9 and e.BoundBox.YMax < 24.1 and e.BoundBox.ZMin > -1e-9,
        "block"), 1.5,
        "all 12 edges of a block on a plate: 4 convex corner patches on top, the base "
        "(concave) and the verticals (convex) rounded in two passes"))
    out += skewed_corner_cases()
    return out


def parallelogram_prism():
    """A prism 20 mm high over a parallelogram with corners at 71.6 and 108.4 degrees."""
    points = [(0, 0), (20, 0), (26, 18), (6, 18)]
    wire = Part.makePolygon([V(x, y, 0) for x, y in points] + [V(0, 0, 0)])
    return Part.Face(wire).extrude(V(0, 0, 20))


def skewed_corner_cases():
    """Trihedral corners whose blends' end sections meet at other than 90 degrees: in G2
    their blends end flat to fourth order (flat_ends.py)."""
    prism_shape = parallelogram_prism()
    wedge_shape, _ = wedge(60)
    return [
        Case("prism_skewed_corner", prism_shape, at_vertex(prism_shape, V(26, 18, 20)), 2.0,
             "three convex edges at a parallelogram prism's corner: the end sections meet at "
             "71.6 degrees on the top face"),
        Case("wedge_all_edges", wedge_shape, every_edge(wedge_shape), 2.0,
             "every edge of a 60-degree triangular prism: six skewed corner patches"),
    ]


def tilted_top(solid, degrees, axis=V(1, 0, 0), height=20.0):
    """``solid`` cut by a plane through (0, 0, height) tilted by ``degrees`` about ``axis``."""
    cutter = Part.makeBox(100, 100, 50, V(-50, -50, height))
    cutter.rotate(V(0, 0, height), axis, degrees)
    return solid.cut(cutter).removeSplitter()


def skewed_curved_cases():
    """Skewed trihedral corners whose skewed contact lies on a curved face: the flat ends'
    rows follow the face's own third and fourth order terms there.  In G1 too, where
    they are rounded as in G2 (round_edges.py)."""
    cylinder = tilted_top(Part.makeCylinder(20, 30, V(0, 0, 0), V(0, 0, 1), 90), 15)
    cone = tilted_top(Part.makeCone(20, 12, 30, V(0, 0, 0), V(0, 0, 1), 90), 15)
    rim = [v.Point for v in cone.Vertexes
           if abs(v.Point.y) < 1e-9 and v.Point.z > 19.9 and v.Point.x > 1][0]
    return [
        Case("tilted_cylinder_corner", cylinder, at_vertex(cylinder, V(20, 0, 20)), 2.0,
             "a quarter cylinder under a top tilted by 15 degrees: its rim corner's end "
             "sections meet at 75.1 degrees on the cylinder"),
        Case("tilted_cone_corner", cone, at_vertex(cone, rim), 1.5,
             "the same on a quarter cone"),
    ]


def pyramid(base, top):
    """The pyramid over the polygon ``base`` ((x, y) pairs at z = 0) with apex ``top``."""
    wire = Part.makePolygon([V(x, y, 0) for x, y in base] + [V(*base[0], 0)])
    return Part.makeLoft([wire, Part.Vertex(top)], True, True)


def regular_polygon(n, radius):
    """(x, y) corners of a regular n-gon, an edge parallel to the x axis."""
    return [(radius * math.cos(2 * math.pi * (k + 0.5) / n - math.pi / 2),
             radius * math.sin(2 * math.pi * (k + 0.5) / n - math.pi / 2)) for k in range(n)]


def pyramid_pit():
    """A 30 x 30 x 15 block with an upside-down square pyramid (base 16 x 16 on the top
    face, apex 9 mm deep, off the centre) cut from it."""
    block = Part.makeBox(30, 30, 15, V(-15, -15, -15))
    base = [(-8, -8), (8, -8), (8, 8), (-8, 8)]
    wire = Part.makePolygon([V(x, y, 0) for x, y in base] + [V(-8, -8, 0)])
    pit = Part.makeLoft([wire, Part.Vertex(V(1.5, -1, -9))], True, True)
    return block.cut(pit).removeSplitter()


def apex_cases():
    """Four or more rounded edges of one kind at a vertex (issue 6); the corners there are
    skewed (in G2 their blends end flat to fourth order, flat_ends.py)."""
    out = []
    square = pyramid(regular_polygon(4, 10.0), V(0, 0, 12))
    out.append(Case("pyramid_apex", square, at_vertex(square, V(0, 0, 12)), 1.5,
                    "a square pyramid's apex: one ball touches all four faces, two corner "
                    "patches meet along the section of a blend of no length"))
    offset = pyramid(regular_polygon(4, 10.0), V(2, -1, 12))
    out.append(Case("pyramid_apex_offset", offset, at_vertex(offset, V(2, -1, 12)), 1.5,
                    "a square pyramid, apex off the centre: two corner patches joined by a "
                    "blend between two opposite faces"))
    oblong = pyramid([(-10, -5), (10, -5), (10, 5), (-10, 5)], V(0, 0, 12))
    out.append(Case("pyramid_apex_oblong", oblong, at_vertex(oblong, V(0, 0, 12)), 0.75,
                    "a pyramid over a 20 x 10 rectangle: the blend between its long faces "
                    "runs along the ridge"))
    five = pyramid(regular_polygon(5, 10.0), V(1.5, 0.8, 12))
    out.append(Case("pentagonal_apex", five, at_vertex(five, V(1.5, 0.8, 12)), 1.5,
                    "a pentagonal pyramid, apex off the centre: three corner patches, two "
                    "blends between faces that share only the apex"))
    six = pyramid(regular_polygon(6, 10.0), V(0, 0, 12))
    out.append(Case("hexagonal_apex", six, at_vertex(six, V(0, 0, 12)), 1.5,
                    "a regular hexagonal pyramid's apex: four corner patches meeting at "
                    "sections"))
    out.append(Case("pyramid_all_edges", square, every_edge(square), 1.0,
                    "every edge of a square pyramid: the apex and four trihedral corners "
                    "at its base, all blends with the apex's rows"))
    pit = pyramid_pit()
    out.append(Case("pyramid_pit_bottom", pit, at_vertex(pit, V(1.5, -1, -9)), 1.5,
                    "the bottom of a pyramidal pit: four concave edges"))
    return out


def skew_solid_cases():
    """Every edge of a solid with no square corner anywhere (G2: 12 corner patches on
    blends with flat ends; their patches bend up to 160 / r, G1's up to 97 / r)."""
    octahedron = skew_octahedron()
    return [Case("skew_octahedron_all_edges", octahedron, every_edge(octahedron), 0.6,
                 "every edge of a skew octahedron: six apexes of four faces")]


def skew_octahedron():
    """A convex solid of eight triangles on six scattered points (every vertex an apex
    of four faces, no two edges square)."""
    points = [V(-8.019, -13.244, -2.484), V(4.204, 11.36, 1.097), V(-5.526, -7.848, 7.487),
              V(16.348, 2.728, -12.333), V(-9.583, 16.0, 2.029), V(-17.321, -0.837, -11.632)]
    triangles = [(0, 2, 5), (0, 3, 2), (0, 5, 3), (1, 2, 3), (1, 3, 4), (1, 4, 2), (2, 4, 5),
                 (3, 5, 4)]
    return Part.Solid(Part.Shell([Part.Face(Part.makePolygon(
        [points[i] for i in t] + [points[t[0]]])) for t in triangles])).removeSplitter()


def every_edge(shape):
    """Names of every edge between two faces (not the seams of closed faces)."""
    def between_two(e):
        faces = shape.ancestorsOfType(e, Part.Face)
        distinct = [f for k, f in enumerate(faces) if not any(f.isSame(g) for g in faces[:k])]
        return len(distinct) == 2
    return edges_where(shape, between_two, "between two faces")


def l_shape():
    """An L: a 20 x 30 x 4 plate and a 20 x 10 x 20 wall standing on its front."""
    return Part.makeBox(20, 30, 4, V(0, -10, 0)).fuse(
        Part.makeBox(20, 10, 20, V(0, -10, 0))).removeSplitter()


def block_on_plate():
    """A 40 x 40 x 5 plate with a 10 x 8 x 10 block standing in its middle."""
    return Part.makeBox(40, 40, 5, V(0, 0, -5)).fuse(
        Part.makeBox(10, 8, 10, V(15, 16, 0))).removeSplitter()
