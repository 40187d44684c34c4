# SPDX-License-Identifier: GPL-3.0-or-later
"""DNurbs tests: unittest modules mirroring the source tree (see docs/testing.md)."""
