# SPDX-License-Identifier: GPL-3.0-or-later
"""Parametric document objects: thin FeaturePython proxies and their make* functions.

Each feature lives in its own module (proxy class ``DNurbsXxx`` and ``makeXxx``);
the geometry work happens in DNurbsWorkbench.geometry or the solver, never here.
Every proxy mixes in ``_state.StateMixin`` and raises input errors from execute()
through ``_errors.feature_errors`` (see docs/features.md).
"""
