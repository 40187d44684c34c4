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
"""

import numpy as np

from ._trim_errors import TrimError
from ._trim_face import trimmed_face
from ._trim_flatten import loop_polygon, signed_area
from ._trim_loops import loop_pieces, reversed_loop

LEAF_RULES = ("slices", "points", "triangles")
DEFAULT_DEPTH = 1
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
                 quadrature=None, threads=1, extra_depth=4):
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
                "polygon_vertices": [len(p) for p in self.polygons],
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

    def simulation(self, material=None, constraints=None, weights="frozen", **options):
        """A ``dn.solver.Simulation`` of the trimmed patch: the element rules set,
        the outside control points held (``constraints`` must come from
        ``self.constraints()``)."""
        from .. import solver

        if constraints is None:
            constraints = self.constraints(weights)
        sim = solver.Simulation(self.model, material, constraints, weights=weights,
                                quadrature=list(self.nq), **options)
        self.apply(sim)
        return sim

    def apply(self, sim, model=0):
        """Set the trimmed rules on the elements of ``sim`` (built with quadrature ``self.nq``)."""
        boxes = sim.elements(model)
        if boxes.shape != self.boxes.shape or not np.allclose(boxes, self.boxes, rtol=0, atol=1e-12):
            raise RuntimeError("trim: the simulation's elements differ from the model's spans")
        for e, (points, weights, status, *_counts) in enumerate(self.rules):
            if status <= 0:  # wholly inside: the solver's own Gauss rule is the same
                sim.set_quadrature(e, points, weights, model=model)

    # -- output
    def face(self, model=None):
        """The valid trimmed ``Part.Face`` of ``model`` (default: this one's geometry)."""
        return trimmed_face((model or self.model).to_part(), self.loops)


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
