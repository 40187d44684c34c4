# SPDX-License-Identifier: GPL-3.0-or-later
"""Reading and writing OpenCASCADE's BREP text (``shape.exportBrepToString()``).

FreeCAD's Python interface cannot replace the geometry under a shape's topology
(OCCT's BRepTools_Modifier), and rebuilding faces from new surfaces and sewing
them loses the sharing of edges, seams and degenerate edges. The BREP text holds
the whole structure explicitly: geometry tables (2D curves, 3D curves,
surfaces), locations, and the topological shapes referring to them by index.
The deformation rewrites the 3D curves, the surfaces and the vertex points and
keeps every topological record and every 2D curve as it is.

The format is OCCT's "BRep Format" specification (CASCADE Topology V1-V3);
records are read token by token, as OCCT's own reader does. Only what the
deformation needs is interpreted: BSpline curve and surface records, lines and
trimmed curves in 2D, locations and shapes; other geometry records are skipped
by their known lengths and kept verbatim.
"""

import numpy as np

from ._ffd_errors import FFDFailure

SECTIONS = ("Curve2ds", "Curves", "Polygon3D", "PolygonOnTriangulations", "Surfaces", "Triangulations",
            "TShapes")
SHAPE_KINDS = ("Ve", "Ed", "Wi", "Fa", "Sh", "So", "CS", "Co")
V1_HEADER = "CASCADE Topology V1, (c) Matra-Datavision"


class Tokens:
    """Whitespace-separated tokens with a cursor."""

    def __init__(self, text):
        self.items = text.split()
        self.pos = 0

    def next(self):
        if self.pos >= len(self.items):
            raise FFDFailure("the shape's BREP text ends too early")
        self.pos += 1
        return self.items[self.pos - 1]

    def peek(self):
        return self.items[self.pos] if self.pos < len(self.items) else None

    def int(self):
        return int(self.next())

    def real(self):
        return float(self.next())

    def take(self, n):
        out = self.items[self.pos:self.pos + n]
        if len(out) < n:
            raise FFDFailure("the shape's BREP text ends too early")
        self.pos += n
        return out

    def expect(self, word):
        got = self.next()
        if got != word:
            raise FFDFailure("the shape's BREP text has %r where %r was expected" % (got, word))


# --- geometry records: lengths, so that unknown kinds can be kept verbatim -------------

def _curve_record(tok, dim):
    """Tokens of one 2D (dim 2) or 3D (dim 3) curve record, its type token first."""
    start = tok.pos
    kind = tok.int()
    fixed = {2: {1: 4, 2: 7, 3: 8, 4: 7, 5: 8}, 3: {1: 6, 2: 13, 3: 14, 4: 13, 5: 14}}[dim]
    if kind in fixed:
        tok.take(fixed[kind])
    elif kind == 6:  # Bezier: rational degree poles
        rational, degree = tok.int(), tok.int()
        tok.take((degree + 1) * (dim + rational))
    elif kind == 7:  # BSpline: rational periodic degree poles knots
        rational, _periodic, _degree, poles, knots = (tok.int() for _ in range(5))
        tok.take(poles * (dim + rational) + 2 * knots)
    elif kind == 8:  # trimmed: first last basis
        tok.take(2)
        _curve_record(tok, dim)
    elif kind == 9:  # offset: distance [direction] basis
        tok.take(1 if dim == 2 else 4)
        _curve_record(tok, dim)
    else:
        raise FFDFailure("unknown %dD curve record type %d in the shape's BREP text" % (dim, kind))
    return tok.items[start:tok.pos]


def _surface_record(tok):
    start = tok.pos
    kind = tok.int()
    fixed = {1: 12, 2: 13, 3: 14, 4: 13, 5: 14}
    if kind in fixed:
        tok.take(fixed[kind])
    elif kind == 6:  # linear extrusion: direction basis curve
        tok.take(3)
        _curve_record(tok, 3)
    elif kind == 7:  # revolution: location direction basis curve
        tok.take(6)
        _curve_record(tok, 3)
    elif kind == 8:  # Bezier: urational vrational udegree vdegree poles
        ur, vr, ud, vd = (tok.int() for _ in range(4))
        tok.take((ud + 1) * (vd + 1) * (3 + (1 if ur or vr else 0)))
    elif kind == 9:
        ur, vr, _up, _vp, _ud, _vd, nu, nv, nuk, nvk = (tok.int() for _ in range(10))
        tok.take(nu * nv * (3 + (1 if ur or vr else 0)) + 2 * (nuk + nvk))
    elif kind == 10:  # rectangular trimmed: u1 u2 v1 v2 basis
        tok.take(4)
        _surface_record(tok)
    elif kind == 11:  # offset: distance basis
        tok.take(1)
        _surface_record(tok)
    else:
        raise FFDFailure("unknown surface record type %d in the shape's BREP text" % kind)
    return tok.items[start:tok.pos]


def _skip_polygons3d(tok, count):
    for _ in range(count):
        nodes, has_parameters = tok.int(), tok.int()
        tok.take(1 + 3 * nodes + (nodes if has_parameters else 0))


def _skip_polygons_on_triangulations(tok, count):
    for _ in range(count):
        nodes = tok.int()
        tok.take(nodes)
        tok.expect("p")
        tok.take(1)
        if tok.int():
            tok.take(nodes)


def _skip_triangulations(tok, count, version):
    for _ in range(count):
        nodes, triangles, has_uv = tok.int(), tok.int(), tok.int()
        has_normals = tok.int() if version >= 3 else 0
        tok.take(1 + 3 * nodes + (2 * nodes if has_uv else 0) + 3 * triangles
                 + (3 * nodes if has_normals else 0))


# --- parsed records -----------------------------------------------------------------

def bspline_curve(tokens, dim):
    """dict(poles (n, dim), weights (n,), knots, mults, degree, periodic) of a type 7 record."""
    tok = Tokens(" ".join(tokens))
    if tok.int() != 7:
        raise FFDFailure("expected a BSpline curve record")
    rational, periodic, degree, n, nk = (tok.int() for _ in range(5))
    width = dim + rational
    raw = np.array(tok.take(n * width), dtype=float).reshape(n, width)
    kt = np.array(tok.take(2 * nk), dtype=float).reshape(nk, 2)
    return {"poles": raw[:, :dim], "weights": raw[:, dim] if rational else np.ones(n),
            "knots": kt[:, 0], "mults": kt[:, 1].astype(int), "degree": degree, "periodic": bool(periodic)}


def bspline_surface(tokens):
    """dict of a type 9 record: poles (nu, nv, 3), weights (nu, nv), knots/mults per
    direction, degrees and periodicity (u first)."""
    tok = Tokens(" ".join(tokens))
    if tok.int() != 9:
        raise FFDFailure("expected a BSpline surface record")
    ur, vr, up, vp, ud, vd, nu, nv, nuk, nvk = (tok.int() for _ in range(10))
    width = 3 + (1 if ur or vr else 0)
    raw = np.array(tok.take(nu * nv * width), dtype=float).reshape(nu, nv, width)
    ku = np.array(tok.take(2 * nuk), dtype=float).reshape(nuk, 2)
    kv = np.array(tok.take(2 * nvk), dtype=float).reshape(nvk, 2)
    return {"poles": raw[..., :3], "weights": raw[..., 3] if width == 4 else np.ones((nu, nv)),
            "knots": (ku[:, 0], kv[:, 0]), "mults": (ku[:, 1].astype(int), kv[:, 1].astype(int)),
            "degrees": (ud, vd), "periodic": (bool(up), bool(vp))}


def _num(x):
    return repr(float(x))


def write_bspline_curve(poles, knots, mults, degree):
    """Tokens of a non-rational, non-periodic 3D BSpline curve record."""
    out = ["7", "0", "0", str(degree), str(len(poles)), str(len(knots))]
    out += [_num(c) for p in poles for c in p]
    out += [tok for k, m in zip(knots, mults) for tok in (_num(k), str(int(m)))]
    return out


def write_bspline_surface(poles, knots, mults, degrees):
    """Tokens of a non-rational, non-periodic BSpline surface record; poles (nu, nv, 3)."""
    nu, nv = poles.shape[:2]
    out = ["9", "0", "0", "0", "0", str(degrees[0]), str(degrees[1]), str(nu), str(nv),
           str(len(knots[0])), str(len(knots[1]))]
    out += [_num(c) for c in poles.reshape(-1)]
    for d in (0, 1):
        out += [tok for k, m in zip(knots[d], mults[d]) for tok in (_num(k), str(int(m)))]
    return out


# --- locations ------------------------------------------------------------------------

def _read_locations(tok, count):
    """[4x4 matrix] of the location records, composites resolved."""
    mats = []
    for _ in range(count):
        kind = tok.int()
        if kind == 1:
            m = np.eye(4)
            m[:3, :] = np.array(tok.take(12), dtype=float).reshape(3, 4)
        elif kind == 2:
            m = np.eye(4)
            while True:
                index = tok.int()
                if index == 0:
                    break
                power = tok.int()
                base = mats[index - 1]
                m = m @ np.linalg.matrix_power(base if power >= 0 else np.linalg.inv(base), abs(power))
        else:
            raise FFDFailure("unknown location record type %d in the shape's BREP text" % kind)
        mats.append(m)
    return mats


# --- shapes ---------------------------------------------------------------------------

def _read_children(tok):
    children = []
    while True:
        word = tok.next()
        if word == "*":
            return children
        children.append((word[0], int(word[1:]), tok.int()))


def _read_vertex(tok, shape):
    shape["tolerance"] = tok.real()
    shape["point"] = np.array([tok.real(), tok.real(), tok.real()])
    while True:  # point representations: dropped on output (they follow the curves)
        tok.real()
        kind = tok.int()
        if kind == 0:
            return
        tok.take({1: 2, 2: 3, 3: 3}[kind])


def _read_edge(tok, shape, version):
    shape["tolerance"] = tok.real()
    shape["same_parameter"], shape["same_range"], shape["degenerated"] = tok.int(), tok.int(), tok.int()
    shape["curve3d"], shape["pcurves"], shape["regularities"] = None, [], []
    while True:
        kind = tok.int()
        if kind == 0:
            return
        if kind == 1:
            c, loc, first, last = tok.int(), tok.int(), tok.real(), tok.real()
            shape["curve3d"] = {"curve": c, "loc": loc, "range": (first, last)}
        elif kind in (2, 3):
            pcurves = [tok.int()]
            regularity = None
            if kind == 3:
                # OCCT writes the second 2D curve and the regularity glued: "4CN"
                word = tok.next()
                digits = len(word) - len(word.lstrip("0123456789"))
                pcurves.append(int(word[:digits]))
                regularity = word[digits:] or tok.next()
            surface, loc, first, last = tok.int(), tok.int(), tok.real(), tok.real()
            if version >= 2:
                tok.take(4)
            shape["pcurves"].append({"pcurves": pcurves, "regularity": regularity, "surface": surface,
                                     "loc": loc, "range": (first, last)})
        elif kind == 4:
            shape["regularities"].append((tok.next(), tok.int(), tok.int(), tok.int(), tok.int()))
        elif kind == 5:
            tok.take(2)
        elif kind == 6:
            tok.take(3)
        elif kind == 7:
            tok.take(4)
        else:
            raise FFDFailure("unknown edge representation %d in the shape's BREP text" % kind)


def _read_face(tok, shape):
    natural = tok.int()
    if natural == 2:
        raise FFDFailure("the shape has a face made of a triangulation only (a mesh); "
                         "deform meshes as Mesh objects")
    shape["natural"], shape["tolerance"] = natural, tok.real()
    shape["surface"], shape["loc"] = tok.int(), tok.int()
    if tok.peek() == "2":  # triangulation: dropped (it no longer fits the surface)
        tok.take(2)


def _read_shapes(tok, count, version):
    shapes = []
    for _ in range(count):
        kind = tok.next()
        if kind not in SHAPE_KINDS:
            raise FFDFailure("unknown shape type %r in the shape's BREP text" % kind)
        shape = {"kind": kind}
        if kind == "Ve":
            _read_vertex(tok, shape)
        elif kind == "Ed":
            _read_edge(tok, shape, version)
        elif kind == "Fa":
            _read_face(tok, shape)
        shape["flags"] = tok.next()
        # children are numbered backwards from the end of the list (1 = the last shape)
        shape["children"] = [(o, count - k, loc) for o, k, loc in _read_children(tok)]
        shapes.append(shape)
    root = tok.next()
    return shapes, (root[0], count - int(root[1:]), tok.int())


def parse(text):
    """The BREP text as a dict: header, version, locations (4x4 matrices), curve2ds /
    curves / surfaces (token lists), shapes (dicts, children as forward 0-based
    indices) and root (orientation, index, location)."""
    start = text.find("CASCADE Topology V")
    if start < 0:
        raise FFDFailure("not a BREP text (no 'CASCADE Topology' header)")
    version = int(text[start + len("CASCADE Topology V")])
    tok = Tokens(text[text.index("\n", start):])
    tok.expect("Locations")
    out = {"header": text[:start], "version": version, "locations": _read_locations(tok, tok.int())}
    for section in SECTIONS:
        tok.expect(section)
        count = tok.int()
        if section == "Curve2ds":
            out["curve2ds"] = [_curve_record(tok, 2) for _ in range(count)]
        elif section == "Curves":
            out["curves"] = [_curve_record(tok, 3) for _ in range(count)]
        elif section == "Polygon3D":
            _skip_polygons3d(tok, count)
        elif section == "PolygonOnTriangulations":
            _skip_polygons_on_triangulations(tok, count)
        elif section == "Surfaces":
            out["surfaces"] = [_surface_record(tok) for _ in range(count)]
        elif section == "Triangulations":
            _skip_triangulations(tok, count, version)
        else:
            out["shapes"], out["root"] = _read_shapes(tok, count, version)
    return out


# --- writing (CASCADE Topology V1, no locations, no triangulations) -------------------

def _shape_lines(shape, count):
    kind = shape["kind"]
    lines = [kind]
    if kind == "Ve":
        lines += [_num(shape["tolerance"]), " ".join(_num(c) for c in shape["point"]), "0 0"]
    elif kind == "Ed":
        lines.append(" %s %d %d %d" % (_num(shape["tolerance"]), shape["same_parameter"], shape["same_range"],
                                       shape["degenerated"]))
        c3 = shape["curve3d"]
        if c3 is not None:
            lines.append("1 %d 0 %s %s" % (c3["curve"], _num(c3["range"][0]), _num(c3["range"][1])))
        for pc in shape["pcurves"]:
            if len(pc["pcurves"]) == 2:
                head = "3 %d %d %s" % (pc["pcurves"][0], pc["pcurves"][1], pc["regularity"])
            else:
                head = "2 %d" % pc["pcurves"][0]
            lines.append("%s %d 0 %s %s" % (head, pc["surface"], _num(pc["range"][0]), _num(pc["range"][1])))
        for regularity, s1, _l1, s2, _l2 in shape["regularities"]:
            lines.append("4 %s %d 0 %d 0" % (regularity, s1, s2))
        lines.append("0")
    elif kind == "Fa":
        lines.append("%d %s %d 0" % (shape["natural"], _num(shape["tolerance"]), shape["surface"]))
    lines.append("")
    lines.append(shape["flags"])
    lines.append(" ".join("%s%d 0" % (o, count - index) for o, index, _loc in shape["children"]) + " *")
    return lines


def write(brep):
    """BREP text of ``brep`` (as parse() returns it, locations ignored: every
    shape and representation is written with the identity location)."""
    shapes = brep["shapes"]
    count = len(shapes)
    lines = [V1_HEADER, "Locations 0"]
    for section, key in (("Curve2ds", "curve2ds"), ("Curves", "curves")):
        lines.append("%s %d" % (section, len(brep[key])))
        lines += [" ".join(r) for r in brep[key]]
    lines += ["Polygon3D 0", "PolygonOnTriangulations 0", "Surfaces %d" % len(brep["surfaces"])]
    lines += [" ".join(r) for r in brep["surfaces"]]
    lines += ["Triangulations 0", "", "TShapes %d" % count]
    for shape in shapes:
        lines += _shape_lines(shape, count)
    o, index, _loc = brep["root"]
    lines += ["", "%s%d 0" % (o, count - index), ""]
    return "\n" + "\n".join(lines)
