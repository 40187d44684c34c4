# SPDX-License-Identifier: GPL-3.0-or-later
"""A D-NURBS surface with trimming loops (§7.2): where its material is, and the
quadrature, constraints and simulation that follow from that.

The densities (mass, damping, tension, rigidity) are zero outside the trim.
Each element's Gauss rule is replaced by one over the material only
(solver_cpp/src/trimming.cpp): empty for elements wholly outside, unchanged for
elements wholly inside, adaptive for elements a loop cuts. A control point
whose basis function is zero on all the material has no mass and no stiffness:
it is held where it is (p = G q + q0, eq. 21), which keeps the system well
posed and leaves it out of the unknowns.

Beyond the paper, the outside part of each cut element gets a faint
"ghost" material, ``ghost`` (default 1e-6) times the real densities (the
ghost penalty of cut finite elements). Without it, a control point whose basis
function meets only a thin sliver of material (cubic basis functions vanish to
third order at the edge of their support) has almost no stiffness: measured on
an 8 x 8 bicubic annulus of size 1 pulled by a spring, such control points
settled 1400-2900 away from the patch, the surface outside the trim folded,
OpenCASCADE reported the face's area as -1.16 (true 0.207) and its mesher ran
for minutes. With a ghost of 1e-8 or 1e-6 they stay within 4 and 3, the area
is right, the energy gains 1e-6 of the outside part's, the inside moves by
about 1e-4 near the slivers only, and control points whose support lies wholly
outside (no cut element) are still held and take no part.
"""

import numpy as np

from ._trim_errors import TrimError
from ._trim_face import trimmed_face
from ._trim_flatten import loop_polygon, signed_area
from ._trim_loops import loop_pieces, reversed_loop

LEAF_RULES = ("slices", "points", "triangles")
DEFAULT_DEPTH = 1
DEFAULT_GHOST = 1e-6
RELATIVE_TOLERANCE = 1e-7  # default polygon deflection, relative to the parameter domain
GAP_FACTOR = 10.0          # loop gaps allowed, in deflections


class TrimmedModel:
    """Trimming loops on a ``dn.solver.Surface``.

    Parameters
    ----------
    model : dn.solver.Surface
    loops : list
        Outer loop first, then holes, in the model's (u, v) (see
        ``_trim_loops``); closed, not crossing, inside the domain.
    tolerance : float, optional
        Deflection of the loops' polygons in parameter units (default
        1e-7 x the larger side of the domain); also the tolerance of the domain
        check. Joints and closure may have gaps up to 10 x this.
    depth : int
        Levels of 2 x 2 subdivision of elements cut by a loop (default 1).
    leaf : str
        Rule in cut cells at the finest level: "slices" (default; integrates
        the inside part up to the polygon's deflection), "points" (the paper's
        rule: Gauss points outside are dropped; converges only as ``depth``
        grows) or "triangles" (exact on the polygon, many points).
    quadrature : (int, int), optional
        Gauss points per direction in every cell (default degree + 2, the
        solver's default).
    ghost : float
        Density of the outside part of cut elements, relative to the material
        (default 1e-6; 0 is the paper's exact zero, see the module docstring).
    threads : int

    Attributes
    ----------
    loops : list of list of dict
        The exact pieces, outer loop counter-clockwise, holes clockwise.
    polygons : list of (k, 2) arrays
    rules : list of (points (k, 2), weights (k,), status, cells, slices, triangles)
        Per element, in the solver's element order; status -1 outside, 1 inside, 0 cut.
    active, outside : (m,) int arrays
        Control points (flat, row-major) touching material, and the others.
    """

    def __init__(self, model, loops, tolerance=None, depth=DEFAULT_DEPTH, leaf="slices",
                 quadrature=None, ghost=DEFAULT_GHOST, threads=1, extra_depth=4):
        from .. import solver

        if not isinstance(model, solver.Surface):
            raise TrimError(f"model: expected a dn.solver.Surface, got {type(model).__name__}")
        if leaf not in LEAF_RULES:
            raise TrimError(f"leaf: must be one of {', '.join(LEAF_RULES)} (got {leaf!r})")
        self.model = model
        (u0, u1), (v0, v1) = model.domain(0), model.domain(1)
        self.domain = np.array([[u0, v0], [u1, v1]])
        size = max(u1 - u0, v1 - v0)
        self.tolerance = RELATIVE_TOLERANCE * size if tolerance is None else float(tolerance)
        if not np.isfinite(self.tolerance) or self.tolerance <= 0:
            raise TrimError(f"tolerance: must be a positive number (got {tolerance!r})")
        self.loops, self.polygons = oriented_loops(loop_pieces(loops, GAP_FACTOR * self.tolerance),
                                                   self.tolerance)
        try:
            self.region = solver._core().TrimRegion(self.polygons, self.domain, self.tolerance)
        except ValueError as error:
            raise TrimError(str(error).replace("trim: ", "", 1)) from None
        self.nq = tuple(quadrature) if quadrature is not None else (model.degree_u + 2,
                                                                     model.degree_v + 2)
        self.depth, self.leaf = int(depth), leaf
        self.ghost = float(ghost)
        if not (np.isfinite(self.ghost) and 0.0 <= self.ghost < 1.0):
            raise TrimError(f"ghost: must be in [0, 1) (got {ghost!r})")
        degree = 2 * (model.degree_u + model.degree_v)  # of N_i N_j on a non-rational element
        self.boxes = element_boxes(model)
        self.rules = self.region.rules(self.boxes.reshape(-1, 4), list(self.nq), self.depth, leaf,
                                       degree, int(extra_depth), int(threads))
        self.status = np.array([rule[2] for rule in self.rules])
        self.active, self.outside = split_control_points(model, self.boxes, self.rules)

    # -- the material region
    def contains(self, u, v):
        """True if (u, v) lies inside the material (not on a loop)."""
        return self.region.side(float(u), float(v)) > 0

    def require_inside(self, u, v, what):
        if not self.contains(u, v):
            raise TrimError(f"{what} at (u={u:g}, v={v:g}) lies outside the trimmed patch")

    @property
    def area(self):
        """Parameter-plane area of the material (of the loops' polygons)."""
        return self.region.area

    def statistics(self):
        """Counts for reports: elements by status, quadrature points, control points."""
        weights = [rule[1] for rule in self.rules]
        return {"elements": len(self.rules), "elements_outside": int(np.sum(self.status < 0)),
                "elements_cut": int(np.sum(self.status == 0)),
                "elements_inside": int(np.sum(self.status > 0)),
                "quadrature_points": int(sum(len(w) for w in weights)),
                "area": float(self.area), "quadrature_area": float(sum(w.sum() for w in weights)),
                "polygon_vertices": [len(p) for p in self.polygons], "ghost": self.ghost,
                "active_control_points": int(len(self.active)),
                "outside_control_points": int(len(self.outside))}

    # -- the solver
    def constraints(self, weights="frozen"):
        """A ``dn.solver.Constraints`` holding every control point outside the
        material (positions, and weights when they are dynamic); add more to it."""
        from .. import solver

        c = solver.Constraints(self.model)
        if len(self.outside):
            c.fix(self.outside)
            if weights == "dynamic":
                hold_weights(c, self.model, self.outside)
        return c

    def hold_loops(self, constraints, loops="outer"):
        """Add point constraints that keep the surface where it is along the
        loops ("outer" or "all"), about three per element side they cross: the
        trimmed edge stays, the inside deforms. Linear while weights are frozen."""
        chosen = self.polygons[:1] if loops == "outer" else self.polygons
        spacing = float(np.min(self.boxes[:, 1] - self.boxes[:, 0])) / 3.0  # smallest element side
        for polygon in chosen:
            for u, v in resampled(polygon, spacing):
                constraints.point(u, v, self.model.evaluate(u, v))
        return constraints

    def simulation(self, material=None, constraints=None, weights="frozen", **options):
        """A ``dn.solver.Simulation`` of the trimmed patch: the element rules and
        densities set, the outside control points held (``constraints`` must come
        from ``self.constraints()``)."""
        from .. import solver

        if material is None:
            material = solver.Material()
        if constraints is None:
            constraints = self.constraints(weights)
        sim = solver.Simulation(self.model, material, constraints, weights=weights,
                                quadrature=list(self.nq), **options)
        self.apply(sim, material)
        return sim

    def apply(self, sim, material, model=0):
        """Set the trimmed rules (and ghost densities) on the elements of ``sim``,
        built with quadrature ``self.nq`` and ``material``. A later
        ``sim.set_material`` does not rescale the per-point densities of cut elements."""
        boxes = sim.elements(model)
        if boxes.shape != self.boxes.shape or not np.allclose(boxes, self.boxes, rtol=0, atol=1e-12):
            raise RuntimeError("trim: the simulation's elements differ from the model's spans")
        densities = material_densities(material)
        for e, (points, weights, status, *_counts) in enumerate(self.rules):
            if status > 0:  # wholly inside: the solver's own Gauss rule is the same
                continue
            if status < 0 or self.ghost == 0.0:
                sim.set_quadrature(e, points, weights, model=model)
                continue
            ghost_points, ghost_weights = gauss_rule(self.boxes[e], self.nq)
            sim.set_quadrature(e, np.vstack([points, ghost_points]),
                               np.concatenate([weights, ghost_weights]), model=model)
            sim.set_density(e, np.vstack([np.tile(densities, (len(weights), 1)),
                                          np.tile(self.ghost * densities, (len(ghost_weights), 1))]),
                            model=model)

    # -- output
    def face(self, model=None):
        """The valid trimmed ``Part.Face`` of ``model`` (default: this one's geometry)."""
        return trimmed_face((model or self.model).to_part(), self.loops)


def resampled(polygon, spacing):
    """Points (k, 2) along a closed polygon, about ``spacing`` apart (arc length)."""
    closed = np.vstack([polygon, polygon[:1]])
    lengths = np.hypot(*np.diff(closed, axis=0).T)
    arc = np.concatenate([[0.0], np.cumsum(lengths)])
    count = max(8, int(np.ceil(arc[-1] / spacing)))
    at = np.linspace(0.0, arc[-1], count, endpoint=False)
    return np.column_stack([np.interp(at, arc, closed[:, 0]), np.interp(at, arc, closed[:, 1])])


def material_densities(material):
    """(7,) densities of a surface material in the solver's sample order: mass,
    damping, tension u, v, rigidity uu, uv, vv."""
    def expand(value, count):
        return [value] * count if np.isscalar(value) else list(value)

    return np.array([material.mass, material.damping] + expand(material.tension, 2)
                    + expand(material.rigidity, 3), dtype=float)


def gauss_rule(box, nq):
    """Tensor Gauss-Legendre rule (points (k, 2), weights (k,)) of an element box (2, 2)."""
    (a, c), (b, d) = box
    x, wx = np.polynomial.legendre.leggauss(nq[0])
    y, wy = np.polynomial.legendre.leggauss(nq[1])
    u, v = a + 0.5 * (b - a) * (x + 1.0), c + 0.5 * (d - c) * (y + 1.0)
    points = np.array([[ui, vj] for ui in u for vj in v])
    weights = np.outer(0.5 * (b - a) * wx, 0.5 * (d - c) * wy).ravel()
    return points, weights


def oriented_loops(loops, deflection):
    """(pieces, polygons) with the outer loop counter-clockwise and holes clockwise."""
    pieces, polygons = [], []
    for index, loop in enumerate(loops):
        polygon = loop_polygon(loop, deflection)
        if (signed_area(polygon) > 0) != (index == 0):
            loop, polygon = reversed_loop(loop), polygon[::-1].copy()
        pieces.append(loop)
        polygons.append(polygon)
    return pieces, polygons


def element_boxes(model):
    """(n_elements, 2, 2) corners of the elements, in the solver's order (u major)."""
    spans_u, spans_v = model.spans(0), model.spans(1)
    return np.array([[[a, c], [b, d]] for a, b in spans_u for c, d in spans_v], dtype=float)


def split_control_points(model, boxes, rules):
    """(active, outside): control points whose basis function meets material, and the rest.

    A B-spline basis function is positive inside every element of its support,
    so an element's control points are those with a non-zero Jacobian column at
    its centre."""
    touched = np.zeros(model.ncp, dtype=bool)
    for box, rule in zip(boxes, rules):
        if not len(rule[1]) or rule[1].sum() <= 0.0:
            continue
        u, v = box.mean(axis=0)
        touched[np.flatnonzero(model.jacobian(u, v)[0, 0::4])] = True
    return np.flatnonzero(touched), np.flatnonzero(~touched)


def hold_weights(constraints, model, indices):
    """Rows w_i = current w_i for the given control points (one block)."""
    import scipy.sparse as sp

    n = len(indices)
    columns = 4 * np.asarray(indices) + 3
    A = sp.coo_matrix((np.ones(n), (np.arange(n), columns)), shape=(n, constraints.ndof))
    constraints.linear(A, -model.p[columns], label="weights of control points outside the trim")
