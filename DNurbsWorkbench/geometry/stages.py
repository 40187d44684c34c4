# SPDX-License-Identifier: GPL-3.0-or-later
"""Rounding in two passes where convex and concave rounded edges meet.

At a trihedral vertex whose three rounded edges are not all of one kind (the
inner edge of an L and the two outer edges around it; a rib's base edge ending
on a plate's front face between two convex edges), the edge of the odd kind is
rounded first (with several such vertices, in as many passes as the order
needs).  Its blend ends on the face the other two edges share and
replaces that face's corner by the blend's end curve, which continues both of
them tangentially: the second pass rounds them as one tangent chain running
over the first blend's end (chain.py), its ball rolling along the first blend.
A convex ball always fits against a concave blend and a concave ball against a
convex one, so the second pass never needs a smaller radius.

The second pass must not run along edges the user did not select; if the
tangent chain would, it is refused with the name of that edge.
"""

import Part

from .continuity import interior_point
from .errors import RadiusTooLarge, RoundError


def _chain_of(plan, edge):
    for i, chain in enumerate(plan.chains):
        if any(link.edge.isSame(edge) for link in chain.links):
            return i
    return None


def _lies_on(edge, original, tol=1e-7):
    """True when ``edge`` (of the rounded solid) is a piece of ``original``."""
    a, b = edge.ParameterRange
    points = [edge.valueAt(a), edge.valueAt(0.5 * (a + b)), edge.valueAt(b)]
    return all(original.distToShape(Part.Vertex(p))[0] < tol for p in points)


def map_edges(solid, named):
    """[(name, edge of ``solid``)]: the longest piece of each original edge."""
    out = []
    for name, original in named:
        pieces = [e for e in solid.Edges if _lies_on(e, original)]
        if not pieces:
            raise RoundError("is no longer an edge after the first blends", name)
        out.append((name, max(pieces, key=lambda e: e.Length)))
    return out


def _groups(plan):
    """Group index of every chain: chains that meet at a corner or a miter are rounded
    in the same pass, since their vertex is built in one piece (the top edges of an
    L's wall form corners with the wall's vertical edges, which wait for the inner
    edge's pass)."""
    parent = list(range(len(plan.chains)))

    def root(i):
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i
    for m in plan.meetings:
        if m.kind in ("corner", "miter"):
            for e in m.ends[1:]:
                parent[root(e.index)] = root(m.ends[0].index)
    return [root(i) for i in range(len(plan.chains))]


def _user_name(step, name, named):
    """``name`` if the user selected it, else the name of the selected edge whose chain
    runs on along it (the edges of a pass's solid have names of their own)."""
    selected = {n for n, _ in named}
    if name in selected:
        return name
    for chain in step.chains:
        if any(link.name == name for link in chain.links):
            return next((l.name for l in chain.links if l.name in selected), chain.name)
    return name


def _on_earlier_blend(step, name, original):
    """True when the link ``name`` of the pass ``step`` runs along a face that an
    earlier pass made (a face on no surface of the ``original`` solid)."""
    if step is None:
        return False
    links = [link for chain in step.chains for link in chain.links if link.name == name]
    for face in (f for link in links for f in link.faces):
        probe = interior_point(face)
        if all(old.Surface.value(*old.Surface.parameter(probe)).distanceToPoint(probe) > 1e-6
               for old in original.Faces):
            return True
    return False


def _layers(plan):
    """Chain indices in rounding order: [[first pass], [second pass], ...].

    At each ``sequence`` vertex the odd-kind chain goes before the two others (with
    every chain of their groups, _groups); the passes are the layers of that order
    (RoundError when it has a cycle).
    """
    group = _groups(plan)
    before = {g: set() for g in group}           # group -> groups rounded before it
    for m in plan.sequence:
        for e in m.ends:
            if e.index != m.minority:
                before[group[e.index]].add(group[m.minority])
    layers, done = [], set()
    while len(done) < len(before):
        ready = [g for g in before if g not in done and before[g] <= done]
        if not ready:
            g = next(g for g in before if g not in done)
            i = next(i for i, h in enumerate(group) if h == g)
            m = next((m for m in plan.sequence if any(group[e.index] == g for e in m.ends)),
                     plan.sequence[0])
            raise RoundError("%s would have to be rounded both before and after the edges "
                             "it meets; round the edges in separate steps"
                             % plan.chains[i].name, m.name)
        layers.append(sorted(i for i, h in enumerate(group) if h in ready))
        done.update(ready)
    return layers


def round_in_stages(plan, named, settings, plan_class):
    """(solid, report) rounding ``plan``'s chains pass by pass (``_layers``).

    plan : the single-pass plan (round_edges._Plan) that found ``sequence`` vertices.
    plan_class : that class, to plan each pass on the solid of the pass before.
    """
    selected = [e for _, e in named]
    forbidden = [(e, "Edge%d" % (i + 1)) for i, e in enumerate(plan.solid.Edges)
                 if not any(e.isSame(s) for s in selected)]
    solid, infos = plan.solid, []
    for k, layer in enumerate(_layers(plan)):
        edges = [(n, e) for n, e in named if _chain_of(plan, e) in layer]
        if k:
            edges = map_edges(solid, edges)
        step = None
        try:
            step = plan_class(solid, edges, settings, forbidden)
            if step.sequence:
                raise RoundError("convex and concave rounded edges meet here in a way that "
                                 "cannot be rounded pass by pass", step.sequence[0].name)
            solid, info = step.round()
        except RoundError as exc:
            if not k:
                raise
            earlier = ", ".join(plan.chains[i].name for i in _layers(plan)[k - 1])
            if isinstance(exc, RadiusTooLarge) and _on_earlier_blend(step, exc.element,
                                                                     plan.solid):
                raise RoundError("in pass %d the rolling ball runs off the blends of %s made "
                                 "before onto the next face (the faces it rolls on change "
                                 "along the edge, which passes do not handle yet; at %.4g mm "
                                 "it stays on them only up to about %.3g mm)"
                                 % (k + 1, earlier, exc.radius, exc.limit or 0.0),
                                 _user_name(step, exc.element, named)) from None
            raise RoundError("%s (pass %d, rolling over the blends of %s made before; where "
                             "the ball leaves them the vertex cannot be rounded in passes)"
                             % (exc, k + 1, earlier), exc.element) from None
        infos.append(info)
    info = {"stages": infos}
    for key in ("time_build", "time_assemble", "time_validate", "corners"):
        info[key] = sum(i[key] for i in infos)
    seams = [i["seams"] for i in infos if i["seams"]]
    info["seams"] = ({k: max(s[k] for s in seams) for k in seams[0]} if seams else None)
    info["samples"] = [x for i in infos for x in i["samples"]]
    info["relax"] = [x for i in infos for x in i["relax"]]
    return solid, info
