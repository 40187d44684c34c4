# SPDX-License-Identifier: GPL-3.0-or-later
"""The swing feature: ``dn.makeSwing(profile_obj, trajectory_obj)`` (shared/API.md §3).

A ``Part::FeaturePython`` whose Shape is Piegl's swung surface of its profile
(in the XZ plane of ``Axes``) and trajectory (in its XY plane), exactly
(``geometry.swing``), closed into a solid; the generators are D-NURBS curves
made from linked edges, with springs and constraints as properties
(``_cross_section_feature``). It recomputes whenever a linked edge changes.
"""

from ._checks import require_number
from ._cross_section_feature import COMMON_PROPERTIES, CrossSectionFeature, make_feature
from ._state import StateMixin

SWING_PROPERTIES = (
    ("App::PropertyFloat", "Alpha", "Swing",
     "Piegl's scale factor alpha: S = (alpha Px Tx, alpha Px Ty, Pz)", 1.0),
    ("App::PropertyPlacement", "Axes", "Swing",
     "The swing's coordinate system: the profile lies in its XZ plane, the trajectory in its "
     "XY plane, and the swing turns about its z axis", None),
)


class DNurbsSwing(CrossSectionFeature, StateMixin):
    """Proxy of the swing feature; the work is in ``geometry.swing``."""

    properties = COMMON_PROPERTIES + SWING_PROPERTIES

    def build(self, obj, profile, trajectory, options):
        from ..geometry.swing import swing_result
        alpha = require_number(obj, "Alpha", "finite and not 0")
        frame = None if obj.Axes.isIdentity() else obj.Axes
        return swing_result(profile, trajectory, alpha=alpha, frame=frame, **options)


def makeSwing(profile_obj, trajectory_obj, name="Swing", **properties):
    """A swing feature of ``profile_obj`` (XZ plane) around ``trajectory_obj`` (XY plane).

    Parameters
    ----------
    profile_obj, trajectory_obj : App.DocumentObject, or (object, [edge names])
        Objects whose edges are the generators (all their edges when no names
        are given).
    name : str
        Name of the new object.
    **properties
        Initial property values (Alpha, Axes, Solid, springs, ...; docs/cross_sections.md).

    Returns the new ``Part::FeaturePython``, recomputed once.
    """
    return make_feature(DNurbsSwing, _view_provider, profile_obj, trajectory_obj, name, properties)


def _view_provider(vobj):
    from ..gui.swing_view_provider import ViewProviderDNurbsSwing
    ViewProviderDNurbsSwing(vobj)
