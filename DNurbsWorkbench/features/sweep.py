# SPDX-License-Identifier: GPL-3.0-or-later
"""The sweep feature: ``dn.makeSweep(profile_obj, trajectory_obj)`` (shared/API.md §3).

A ``Part::FeaturePython`` whose Shape is the generalized cylinder of its
profile swept along its trajectory (``geometry.sweep``), both D-NURBS
generators made from linked edges; springs and constraints on the generators
and springs on the surface are properties (``_cross_section_feature``). It
recomputes whenever a linked edge changes.
"""

from ._cross_section_feature import (COMMON_ENUMERATIONS, COMMON_PROPERTIES,
                                     CrossSectionFeature, make_feature)
from ._state import StateMixin

FRAMES = {"Rotation-minimizing": "rotation-minimizing", "Translate": "translate"}

SWEEP_PROPERTIES = (
    ("App::PropertyEnumeration", "Frame", "Sweep",
     "Rotation-minimizing: the sections turn with the trajectory without twisting; "
     "Translate: every section is a translated copy of the profile", "Rotation-minimizing"),
)


class DNurbsSweep(CrossSectionFeature, StateMixin):
    """Proxy of the sweep feature; the work is in ``geometry.sweep``."""

    properties = COMMON_PROPERTIES + SWEEP_PROPERTIES
    enumerations = dict(COMMON_ENUMERATIONS, Frame=list(FRAMES))

    def build(self, obj, profile, trajectory, options):
        from ..geometry.sweep import sweep_result
        return sweep_result(profile, trajectory, frame=FRAMES[obj.Frame], **options)


def makeSweep(profile_obj, trajectory_obj, name="Sweep", **properties):
    """A sweep feature: ``profile_obj`` swept along ``trajectory_obj``.

    Parameters
    ----------
    profile_obj, trajectory_obj : App.DocumentObject, or (object, [edge names])
        Objects whose edges are the generators (all their edges when no names
        are given: e.g. a sketch holding one curve or a connected chain).
    name : str
        Name of the new object.
    **properties
        Initial property values (Frame, Solid, springs, ...; docs/cross_sections.md).

    Returns the new ``Part::FeaturePython``, recomputed once.
    """
    return make_feature(DNurbsSweep, _view_provider, profile_obj, trajectory_obj, name, properties)


def _view_provider(vobj):
    from ..gui.sweep_view_provider import ViewProviderDNurbsSweep
    ViewProviderDNurbsSweep(vobj)
