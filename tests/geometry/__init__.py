# SPDX-License-Identifier: GPL-3.0-or-later
"""Tests of DNurbsWorkbench.geometry (rounding and its independent seam checker)."""
