# SPDX-License-Identifier: GPL-3.0-or-later
"""Errors of the free-form deformation (geometry/ffd.py)."""


class FFDError(ValueError):
    """Bad input to ``ffd``: the message names the argument and the value."""


class FFDFailure(RuntimeError):
    """Valid input, but the deformed shape could not be built as asked (e.g. the
    approximation tolerance cannot be met); the message says what to change."""
