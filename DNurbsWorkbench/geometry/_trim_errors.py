# SPDX-License-Identifier: GPL-3.0-or-later
"""The error of trimming (§7.2): bad loops, springs outside the trim, invalid faces."""


class TrimError(ValueError):
    """A trimming loop or trimmed patch is unusable as given; the message says
    which loop ("the outer loop", "hole 2") or which input, and why."""


def loop_name(index):
    """The designer's name of loop ``index``: loop 0 is the outer one."""
    return "the outer loop" if index == 0 else f"hole {index}"
