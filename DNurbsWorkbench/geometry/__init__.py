# SPDX-License-Identifier: GPL-3.0-or-later
"""Geometry level: Part shapes in, Part shapes out, no document (shared/API.md §2)."""
