# SPDX-License-Identifier: GPL-3.0-or-later
"""A B-rep shape through a deformation map: same topology, new geometry.

The shape is converted to NURBS (``toNurbs``: every face a B-spline surface with
explicit 2D curves), written as BREP text, and rewritten (_ffd_brep): each
surface is replaced by a cubic B-spline approximating F(S(u, v)) in the same
parameters, each edge's 3D curve by one approximating F(C(t)) on the same
range, each vertex point by its image; the 2D curves stay as they are, which
keeps seams, degenerate edges and the sharing of edges between faces intact.
Tolerances of edges and vertices are set to the measured gaps between the new
curves and the new surfaces along the 2D curves. Locations are baked into the
geometry (a sub-shape placed twice becomes two sub-shapes).
"""

import numpy as np

from . import _ffd_brep as brep
from . import _ffd_records as records
from ._ffd_approx import fit_curve, fit_surface, initial_breaks, require
from ._ffd_errors import FFDFailure

MIN_TOLERANCE = 1e-7  # OpenCASCADE's Precision::Confusion
PCURVE_SAMPLES = 257
UV_MARGIN = 0.01  # of the sampled extent of the 2D curves, for what the samples miss


def _apply(M, X):
    return X @ M[:3, :3].T + M[:3, 3]


class _Placements:
    """Distinct 4x4 matrices, equal within round-off, numbered."""

    def __init__(self, size):
        self.mats = []
        self.tol = 1e-9 * max(1.0, size)

    def id(self, M):
        for k, N in enumerate(self.mats):
            if np.abs(M - N).max() <= self.tol:
                return k
        self.mats.append(M)
        return len(self.mats) - 1


class _Rewrite:
    """One deformation of one parsed BREP (see deform_brep)."""

    def __init__(self, parsed, fmap, tol):
        self.b = parsed
        self.fmap = fmap
        self.tol = tol
        self.locations = [np.eye(4)] + list(parsed["locations"])
        self.placements = _Placements(fmap.lattice.length)
        self.shapes = []          # the expanded shapes, children before parents
        self.surfaces = {}        # (record, placement id) -> dict
        self.curve2ds = {}
        self.report = {"faces": 0, "edges": 0, "surface_error": 0.0, "curve_error": 0.0, "surface_poles": 0,
                       "edge_tolerance": 0.0}

    # --- 1. expand instances, bake locations --------------------------------------------
    def expand(self):
        memo = {}

        def visit(index, G):
            key = (index, self.placements.id(G))
            if key in memo:
                return memo[key]
            old = self.b["shapes"][index]
            children = [(o, visit(child, G @ self.locations[loc]), 0) for o, child, loc in old["children"]]
            shape = dict(old, children=children, G=G)
            if old["kind"] == "Ed":
                shape["pcurves"] = [dict(pc) for pc in old["pcurves"]]
            self.shapes.append(shape)
            memo[key] = len(self.shapes) - 1
            return memo[key]

        o, root, loc = self.b["root"]
        self.root = (o, visit(root, self.locations[loc]), 0)
        self._name_faces_and_edges()

    def _name_faces_and_edges(self):
        # FreeCAD's Face1/Edge1 numbering: first visit in a depth-first walk from the root
        self.names = {}
        counters = {"Fa": 0, "Ed": 0}

        def walk(index):
            shape = self.shapes[index]
            kind = shape["kind"]
            if kind in counters and index not in self.names:
                counters[kind] += 1
                self.names[index] = ("Face%d" if kind == "Fa" else "Edge%d") % counters[kind]
            for _, child, _ in shape["children"]:
                walk(child)
        walk(self.root[1])

    def _surface_key(self, record, G, loc):
        M = G @ self.locations[loc]
        key = (record, self.placements.id(M))
        if key not in self.surfaces:
            self.surfaces[key] = {"record": record, "M": M, "pcurves": [], "natural": False, "faces": []}
        return key

    # --- 2. collect what each surface must cover -----------------------------------------
    def collect(self):
        for index, shape in enumerate(self.shapes):
            if shape["kind"] == "Fa":
                key = self._surface_key(shape["surface"], shape["G"], shape["loc"])
                shape["surface_key"] = key
                self.surfaces[key]["natural"] |= bool(shape["natural"])
                self.surfaces[key]["faces"].append(self.names.get(index, "a face"))
            elif shape["kind"] == "Ed":
                for pc in shape["pcurves"]:
                    key = self._surface_key(pc["surface"], shape["G"], pc["loc"])
                    pc["surface_key"] = key
                    self.surfaces[key]["pcurves"] += [(c, pc["range"]) for c in pc["pcurves"]]
                shape["regularities"] = [
                    (reg, self._surface_key(s1, shape["G"], l1), self._surface_key(s2, shape["G"], l2))
                    for reg, s1, l1, s2, l2 in shape["regularities"]]

    def curve2d(self, index):
        if index not in self.curve2ds:
            self.curve2ds[index] = records.curve2d(self.b["curve2ds"][index - 1])
        return self.curve2ds[index]

    # --- 3. new surfaces ------------------------------------------------------------------
    def _uv_box(self, entry, surface):
        """The parameter rectangle the new surface must cover: the 2D curves of its
        faces, densely sampled, with a margin (cut at the ends of a non-periodic
        domain), or the whole domain for a face bounded by it."""
        if entry["natural"] or not entry["pcurves"]:
            return [surface.domain[0], surface.domain[1]]
        uv = np.vstack([self.curve2d(c).values(np.linspace(a, b, PCURVE_SAMPLES)) for c, (a, b) in entry["pcurves"]])
        box = []
        for d in (0, 1):
            lo, hi = float(uv[:, d].min()), float(uv[:, d].max())
            if hi - lo <= 1e-12 * (1 + abs(lo)):
                box.append(surface.domain[d])
                continue
            margin = UV_MARGIN * (hi - lo)
            lo, hi = lo - margin, hi + margin
            if surface.periods[d] is None:
                lo, hi = max(lo, surface.domain[d][0]), min(hi, surface.domain[d][1])
            box.append((lo, hi))
        return box

    def _shape_of_sides(self, world, us, vs):
        """closed (u, v) and collapsed sides of the original surface on this box."""
        size = 1e-9 * self.fmap.lattice.length
        g = world(us[[0, -1]], vs)
        h = world(us, vs[[0, -1]])
        closed = (np.abs(g[0] - g[1]).max() <= size, np.abs(h[:, 0] - h[:, 1]).max() <= size)
        collapsed = [side for side, row in (("u0", g[0]), ("u1", g[1]), ("v0", h[:, 0]), ("v1", h[:, 1]))
                     if np.abs(row - row.mean(axis=0)).max() <= size]
        return closed, collapsed

    def surfaces_out(self):
        out = []
        for key, entry in self.surfaces.items():
            surface = records.BSplineSurfaceRecord(self.b["surfaces"][entry["record"] - 1])
            (a, b), (c, d) = self._uv_box(entry, surface)
            M = entry["M"]

            def world(us, vs, surface=surface, M=M):
                return _apply(M, surface.grid(us, vs).reshape(-1, 3)).reshape(len(us), len(vs), 3)

            def deformed(us, vs, world=world):
                return self.fmap(world(us, vs).reshape(-1, 3)).reshape(len(us), len(vs), 3)

            closed, collapsed = self._shape_of_sides(world, np.linspace(a, b, 9), np.linspace(c, d, 9))
            fitted = fit_surface(deformed, initial_breaks(a, b, *surface.breaks(0, a, b)),
                                 initial_breaks(c, d, *surface.breaks(1, c, d)), self.tol,
                                 closed=closed, collapsed=collapsed)
            spline, error = require(fitted, self.tol, ", ".join(entry["faces"]) or "a surface")
            entry["new"] = spline
            entry["index"] = len(out) + 1
            out.append(brep.write_bspline_surface(spline.poles, [b.x for b in spline.breaks],
                                                  [b.mults() for b in spline.breaks], (3, 3)))
            self.report["surface_error"] = max(self.report["surface_error"], error)
            self.report["surface_poles"] += spline.poles.shape[0] * spline.poles.shape[1]
            self.report["faces"] += len(entry["faces"])
        return out

    # --- 4. new 3D curves, tolerances -----------------------------------------------------
    def curves_out(self):
        out = []
        for index, shape in enumerate(self.shapes):
            if shape["kind"] != "Ed" or shape["curve3d"] is None:
                continue
            c3 = shape["curve3d"]
            curve = records.curve3d(self.b["curves"][c3["curve"] - 1])
            M = shape["G"] @ self.locations[c3["loc"]]
            a, b = c3["range"]

            def deformed(t, curve=curve, M=M):
                return self.fmap(_apply(M, curve.values(t)))

            fitted = fit_curve(deformed, initial_breaks(a, b, *curve.breaks(a, b)), self.tol)
            spline, error = require(fitted, self.tol, self.names.get(index, "an edge"))
            shape["new_curve"] = spline
            shape["curve3d"] = {"curve": len(out) + 1, "loc": 0, "range": (a, b)}
            out.append(brep.write_bspline_curve(spline.poles, spline.breaks[0].x, spline.breaks[0].mults(), 3))
            self.report["curve_error"] = max(self.report["curve_error"], error)
            self.report["edges"] += 1
        return out

    def vertex_point(self, shape):
        return self.fmap(_apply(shape["G"], shape["point"][None, :]))[0]

    def _edge_gap(self, shape, stretch):
        """The new tolerance of an edge: the largest distance between its new 3D
        curve (its vertex, if degenerate) and its images through its 2D curves on
        the new surfaces, with a margin; at least its old one, stretched."""
        curve = shape.get("new_curve")
        spans = curve.breaks[0].spans if curve is not None else 8
        gap = 0.0
        for pc in shape["pcurves"]:
            a, b = pc["range"]
            t = np.linspace(a, b, max(33, 4 * spans))
            surface = self.surfaces[pc["surface_key"]]["new"]
            images = [surface.surface_points(self.curve2d(c).values(t)) for c in pc["pcurves"]]
            if curve is not None:
                ref = curve.curve_points(t)
            elif shape["degenerated"]:
                ref = self.vertex_point(self.shapes[shape["children"][0][1]])[None, :]
            else:  # no 3D curve: the images must agree with each other
                ref = images[0]
            for image in images:
                gap = max(gap, float(np.linalg.norm(image - ref, axis=1).max()))
        return max(1.5 * gap, stretch * shape["tolerance"], MIN_TOLERANCE)

    def tolerances(self, stretch):
        vertex_tol = {}
        for shape in self.shapes:
            if shape["kind"] != "Ed":
                continue
            shape["tolerance"] = self._edge_gap(shape, stretch)
            self.report["edge_tolerance"] = max(self.report["edge_tolerance"], shape["tolerance"])
            for o, child, _ in shape["children"]:
                ends = self._end_gaps(shape, o, self.shapes[child])
                vertex_tol[child] = max(vertex_tol.get(child, 0.0), shape["tolerance"], 1.5 * ends)
        for index, shape in enumerate(self.shapes):
            if shape["kind"] == "Ve":
                shape["tolerance"] = max(vertex_tol.get(index, 0.0), stretch * shape["tolerance"], MIN_TOLERANCE)
            elif shape["kind"] == "Fa":
                shape["tolerance"] = max(shape["tolerance"], MIN_TOLERANCE)

    def _end_gaps(self, edge, orientation, vertex):
        if orientation not in "+-":
            return 0.0
        end = 0 if orientation == "+" else 1
        point = self.vertex_point(vertex)
        gaps = []
        if edge.get("new_curve") is not None:
            t = edge["curve3d"]["range"][end]
            gaps.append(np.linalg.norm(edge["new_curve"].curve_points(np.array([t]))[0] - point))
        for pc in edge["pcurves"]:
            t = np.array([pc["range"][end]])
            surface = self.surfaces[pc["surface_key"]]["new"]
            for c in pc["pcurves"]:
                gaps.append(np.linalg.norm(surface.surface_points(self.curve2d(c).values(t))[0] - point))
        return float(max(gaps, default=0.0))

    # --- 5. write -------------------------------------------------------------------------
    def text(self, surfaces, curves):
        shapes = []
        for shape in self.shapes:
            out = dict(shape)
            flags = list(shape["flags"])
            flags[1], flags[2], flags[6] = "1", "0", "0"  # modified, to be checked, convexity unknown
            out["flags"] = "".join(flags)
            if shape["kind"] == "Ve":
                out["point"] = self.vertex_point(shape)
            elif shape["kind"] == "Fa":
                out["surface"] = self.surfaces[shape["surface_key"]]["index"]
            elif shape["kind"] == "Ed":
                out["pcurves"] = [dict(pc, surface=self.surfaces[pc["surface_key"]]["index"])
                                  for pc in shape["pcurves"]]
                out["regularities"] = [(reg, self.surfaces[k1]["index"], 0, self.surfaces[k2]["index"], 0)
                                       for reg, k1, k2 in shape["regularities"]]
            shapes.append(out)
        return brep.write({"curve2ds": self.b["curve2ds"], "curves": curves, "surfaces": surfaces,
                           "shapes": shapes, "root": self.root})


def deform_brep(shape, fmap, tol, stretch=1.0):
    """(the deformed Part.Shape, report dict) of a B-rep ``shape`` through ``fmap``.

    tol: approximation tolerance (mm) at the check points; stretch: the map's
    largest local stretch factor (scales the input's own tolerances).
    """
    import Part

    try:
        nurbs = shape.toNurbs()
    except Exception as error:  # OCCT's Standard_Failure arrives as Part.OCCError
        raise FFDFailure("the shape could not be converted to NURBS (%s)" % error) from None
    job = _Rewrite(brep.parse(nurbs.exportBrepToString()), fmap, tol)
    job.expand()
    job.collect()
    surfaces = job.surfaces_out()
    curves = job.curves_out()
    job.tolerances(stretch)
    result = Part.Shape()
    result.importBrepFromString(job.text(surfaces, curves))
    job.report["valid"] = result.isValid()
    if not job.report["valid"]:
        fixed = result.copy()
        fixed.fix(tol, MIN_TOLERANCE, 10 * tol)
        job.report["fixed"] = fixed.isValid()
        if fixed.isValid():
            result = fixed
    job.report["deviation"] = max(job.report["surface_error"], job.report["curve_error"])
    return result, job.report
